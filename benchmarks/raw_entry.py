"""The raw entry point ``module.solve_into`` of a checkout's generated modules, on fixed problems.

For comparing two checkouts of ikgen (e.g. before and after a change of the runtime) where a
same-process A/B is impossible: each measurement runs in a child process with
``PYTHONPATH=<checkout>``, so that it imports that checkout's ``ikgen`` and ``generated/``.
Every checkout gets the same problems: targets = FK of uniform random q within the limits,
starts = a second independent draw (numpy seed 0), solved with the facade's defaults (DLS,
tol 1e-10, start table, wrap turns, closed form where the arm has one), packed by hand so
that nothing but the entry point is timed. Each problem is timed on its own
(``perf_counter_ns`` around the call) over several passes after a warm-up pass; the per-problem
minimum over passes gives the median and mean. It also prints a SHA-256 of the answers (q and
the info rows) so that two checkouts can be checked to give bit-identical answers.

    python benchmarks/raw_entry.py /work/main . --rounds 3 [--n 1000] [--passes 3]

runs the checkouts alternately (A B A B ...) and prints one table row per run and the ratio of
the medians. The machine's load drifts, so read the ratio, not the absolute numbers.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

CONFIGS = (("ur5_urdf", True), ("ur5_urdf", False), ("panda_urdf", True))

_CHILD = r'''
import hashlib, json, sys, time
import numpy as np
import ikgen
n, passes = int(sys.argv[1]), int(sys.argv[2])
out = {"ikgen": ikgen.__file__}
for name, closed_form in json.loads(sys.argv[3]):
    module = __import__("generated." + name, fromlist=["_"])
    dof, m = module.DOF, module.TASK_DIM
    rng = np.random.default_rng(0)
    lower, upper = module.Q_LOWER, module.Q_UPPER
    qs = rng.uniform(lower, upper, size=(n, dof))
    starts = rng.uniform(lower, upper, size=(n, dof))
    targets = np.empty((n, 4, 4))
    for k in range(n):
        module.fk(qs[k], targets[k])
    params = np.concatenate([[1e-10, 0.1, 3.0, 0.0], np.ones(m)])
    aids = 1 | 2 | (4 if closed_form else 0)  # start table, wrap turns, closed form
    iparams = np.array([1, 5000, 500, 0, 0, 50, aids], dtype=np.int64)
    ws = np.empty(module.WORKSPACE_SIZE)
    hist = np.empty((0, dof + 1))
    q_out = np.empty((n, dof))
    info = np.empty((n, 8))
    solve = module.solve_into
    best = np.full(n, np.inf)
    clock = time.perf_counter_ns
    for p in range(passes + 1):  # pass 0: warm-up (compile or load the cache), not counted
        for k in range(n):
            t0 = clock()
            solve(targets[k], starts[k], params, iparams, q_out[k], ws, hist)
            t1 = clock()
            info[k] = ws[:8]
            if p:
                best[k] = min(best[k], t1 - t0)
    us = best * 1e-3
    digest = hashlib.sha256(q_out.tobytes() + info[:, :8].tobytes()).hexdigest()
    out[f"{name}{'' if closed_form else ' (numeric)'}"] = {
        "median_us": float(np.median(us)), "mean_us": float(np.mean(us)),
        "mean_iter": float(np.mean(info[:, 1])), "converged": float(np.mean(info[:, 0] == 0)), "sha256": digest}
print(json.dumps(out))
'''


def run(checkout: str, n: int, passes: int) -> dict:
    """One child process on ``checkout``: {config: {median_us, mean_us, mean_iter, converged, sha256}}."""
    env = dict(os.environ, PYTHONPATH=os.path.abspath(checkout))
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
        env.setdefault(var, "1")
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(n), str(passes), json.dumps(CONFIGS)],
                          cwd=os.path.abspath(checkout), env=env, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"{checkout}: child failed\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkouts", nargs="+", help="checkout roots (each with ikgen/ and generated/)")
    parser.add_argument("--n", type=int, default=1000, help="problems per robot (default 1000)")
    parser.add_argument("--passes", type=int, default=3, help="timed passes over the problems (default 3)")
    parser.add_argument("--rounds", type=int, default=3, help="runs of each checkout, alternating (default 3)")
    args = parser.parse_args(argv)
    results = {c: [] for c in args.checkouts}
    print("| round | checkout | robot | median µs | mean µs | mean iterations | converged | answers sha256 |")
    print("|---:|---|---|---:|---:|---:|---:|---|")
    for r in range(args.rounds):
        for checkout in args.checkouts:
            res = run(checkout, args.n, args.passes)
            results[checkout].append(res)
            for config, row in res.items():
                if config == "ikgen":
                    continue
                print(f"| {r + 1} | {checkout} | {config} | {row['median_us']:.2f} | {row['mean_us']:.2f} | "
                      f"{row['mean_iter']:.3f} | {row['converged']:.3f} | {row['sha256'][:16]} |", flush=True)
    base = args.checkouts[0]
    configs = [k for k in results[base][0] if k != "ikgen"]
    print()
    print("| robot | " + " | ".join(f"median of medians ratio {c} / {base}" for c in args.checkouts[1:])
          + " | answers identical |")
    print("|---|" + "---:|" * (len(args.checkouts) - 1) + "---|")
    for config in configs:
        def median(c):
            values = sorted(run_[config]["median_us"] for run_ in results[c])
            return values[len(values) // 2]
        ratios = " | ".join(f"{median(c) / median(base):.3f}" for c in args.checkouts[1:])
        digests = {run_[config]["sha256"] for c in args.checkouts for run_ in results[c]}
        print(f"| {config} | {ratios} | {'yes' if len(digests) == 1 else 'NO'} |")
    print()
    for c in args.checkouts:
        print(f"{c}: ikgen from {results[c][0]['ikgen']}")


if __name__ == "__main__":
    main()
