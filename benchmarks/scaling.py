"""How ikgen's costs grow with the number of joints, on random serial chains (standard DH,
random a / alpha / d, revolute joints within [-pi, pi]).

Run from the repository root:

    PYTHONPATH=. python benchmarks/scaling.py [--joints 2 3 4 5 6 7 8 9 10 12] [--extra 14 16]
        [--solves 200] [--seed 0] [--timeout 600] [--out benchmarks/results]

Per joint count, each step in its own fresh Python process:
- build: ikgen.api.build([file], out_dir=tmp) (sympy model + CSE + code generation), timed
  around the call (the import of ikgen.api is reported separately);
- first import + first solve with a cold numba cache (NUMBA_CACHE_DIR = a new tmp dir): the
  numba compile a user pays once per robot;
- fk_jacobian kernel time per call, from a tight loop in a small @numba.njit harness that calls
  module.fk_jacobian many times (no Python call overhead);
- solve time per call: median over --solves random reachable targets (FK of a uniform draw
  within limits, start another draw) of robot.ik (facade) and of the raw module.solve_into.
Targets, reported only: build of a 7-joint arm <= 5 s, of a 12-joint arm <= 30 s.
--extra joint counts run after the main ones and are skipped once --budget seconds are spent.
Writes benchmarks/results/scaling.md and scaling.json (or --out DIR).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import _common
import numpy as np

ROOT = _common.ROOT

BUILD_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import ikgen.api
t1 = time.perf_counter()
res = ikgen.api.build([sys.argv[1]], out_dir=sys.argv[2])
t2 = time.perf_counter()
import sympy
print(json.dumps({"import_s": t1 - t0, "build_s": t2 - t1, "output": res[0].output}))
"""

TARGET_CHILD = r"""
import json, sys
import numpy as np
from ikgen.api import import_generated
robot = import_generated(sys.argv[1]).robot
T = robot.fk(robot.random_q(np.random.default_rng(int(sys.argv[2]))))
print(json.dumps({"target": json.dumps(T.tolist())}))
"""

RUN_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import numpy as np
import numba
from ikgen.api import import_generated
module = import_generated(sys.argv[1])
robot = module.robot
t1 = time.perf_counter()
rng = np.random.default_rng(int(sys.argv[3]))
target = np.array(json.loads(sys.argv[2]))
q0 = robot.random_q(rng)
res = robot.ik(target, q0=q0)
t2 = time.perf_counter()

@numba.njit
def harness(fkj, qs, F, J, reps):
    s = 0.0
    for _ in range(reps):
        for i in range(qs.shape[0]):
            fkj(qs[i], F, J)
            s += J[0, 0] + F[0, 0]
    return s

n, m = robot.dof, robot.task_dim
qs = rng.uniform(robot.lower, robot.upper, size=(64, n))
F = np.empty((4, 4)) if robot.task == "pose" else np.empty(m)
J = np.empty((m, n))
harness(module.fk_jacobian, qs, F, J, 1)
t3 = time.perf_counter()
best = float("inf")
for _ in range(5):
    reps = 2000
    a = time.perf_counter()
    harness(module.fk_jacobian, qs, F, J, reps)
    best = min(best, (time.perf_counter() - a) / (reps * qs.shape[0]))

count = int(sys.argv[4])
qt = rng.uniform(robot.lower, robot.upper, size=(count, n))
starts = rng.uniform(robot.lower, robot.upper, size=(count, n))
targets = [robot.fk(q) for q in qt]
from ikgen.runtime.lie import rotation_error
params, iparams = robot.packed_options()
q_out = np.empty(n); ws = np.empty(module.WORKSPACE_SIZE); hist = np.empty((0, n + 1))
facade, raw, ok, iters = [], [], 0, []
clock = time.perf_counter
for T, s in zip(targets, starts):
    a = clock(); r = robot.ik(T, q0=s); b = clock()
    module.solve_into(T, s, params, iparams, q_out, ws, hist)
    c = clock()
    facade.append(b - a); raw.append(c - b); iters.append(r.iterations)
    Fq = robot.fk(r.q)
    if robot.task == "pose":
        good = np.linalg.norm(Fq[:3, 3] - T[:3, 3]) < 1e-9 and rotation_error(T[:3, :3], Fq[:3, :3]) < 1e-9
    else:
        good = np.max(np.abs(Fq - T)) < 1e-9
    ok += bool(good and robot.within_limits(r.q))
print(json.dumps({"import_s": t1 - t0, "first_solve_s": t2 - t1, "first_converged": bool(res.converged),
                  "harness_compile_s": t3 - t2, "fk_jacobian_s": best, "ops": dict(module.OPS),
                  "solve_median_s": float(np.median(facade)), "solve_p95_s": float(np.percentile(facade, 95)),
                  "raw_median_s": float(np.median(raw)), "raw_p95_s": float(np.percentile(raw, 95)),
                  "success_1e-9": 100.0 * ok / count, "mean_iterations": float(np.mean(iters))}))
"""


def random_chain_yaml(n, rng):
    lines = [f"# Random standard-DH chain, {n} revolute joints (benchmarks/scaling.py).",
             f"name: rand{n}", "description: random DH chain for the scaling benchmark",
             "convention: standard", "joints:"]
    for i in range(n):
        a, d = rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)
        alpha = rng.uniform(-math.pi, math.pi)
        lines.append(f"  - {{name: j{i}, a: {a:.6f}, alpha: {alpha:.6f}, d: {d:.6f}, theta: 0, limits: [-pi, pi]}}")
    return "\n".join(lines) + "\n"


def child(code, args, env, timeout):
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code, *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=timeout)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else f"exit {proc.returncode}")
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    out["process_wall_s"] = wall
    return out


def measure(n, tmp, args, env_base):
    rng = np.random.default_rng([args.seed, n])
    src = os.path.join(tmp, f"rand{n}.yaml")
    with open(src, "w", encoding="utf-8") as fh:
        fh.write(random_chain_yaml(n, rng))
    out_dir = os.path.join(tmp, f"gen{n}")
    os.makedirs(out_dir, exist_ok=True)
    row = {"joints": n}
    build = child(BUILD_CHILD, [src, out_dir], env_base, args.timeout)
    row.update(build_s=build["build_s"], build_import_s=build["import_s"], build_process_s=build["process_wall_s"])
    env = dict(env_base, NUMBA_CACHE_DIR=tempfile.mkdtemp(prefix=f"numba-cold-{n}-", dir=tmp))
    # the target comes from another process with its own numba cache: computing it in the cold
    # child (robot.fk) would compile the fk kernel inside the measured first solve
    fk_env = dict(env_base, NUMBA_CACHE_DIR=tempfile.mkdtemp(prefix=f"numba-fk-{n}-", dir=tmp))
    target = child(TARGET_CHILD, [build["output"], str(args.seed + n)], fk_env, args.timeout)["target"]
    run = child(RUN_CHILD, [build["output"], target, str(args.seed + n), str(args.solves)], env, args.timeout)
    row.update(run)
    row["cold_first_import_solve_s"] = run["import_s"] + run["first_solve_s"]
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--joints", type=int, nargs="*", default=[2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12])
    ap.add_argument("--extra", type=int, nargs="*", default=[14, 16],
                    help="larger joint counts, run only while the time budget lasts")
    ap.add_argument("--budget", type=float, default=420.0, help="seconds after which --extra counts are skipped")
    ap.add_argument("--solves", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=600.0, help="per child process (s)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)

    report = _common.Report("scaling", "Scaling with the number of joints (random DH chains)")
    t_start = time.perf_counter()
    env_base = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env_base.pop("NUMBA_CACHE_DIR", None)
    tmp = tempfile.mkdtemp(prefix="ikgen-bench-scaling-")
    rows, skipped = [], []
    counts = list(args.joints) + [n for n in args.extra if n not in args.joints]
    for n in counts:
        if n in args.extra and n not in args.joints:
            spent = time.perf_counter() - t_start
            last = rows[-1] if rows else None
            guess = 0.0 if last is None else 3.0 * (last.get("build_s", 0) + last.get("cold_first_import_solve_s", 0))
            if spent + guess > args.budget:
                skipped.append(n)
                print(f"{n} joints: skipped (time budget: {spent:.0f} s spent, ~{guess:.0f} s more expected)", flush=True)
                continue
        try:
            row = measure(n, tmp, args, env_base)
        except (RuntimeError, subprocess.SubprocessError) as exc:
            row = {"joints": n, "error": str(exc)[:300]}
        rows.append(row)
        print(f"{n} joints: {json.dumps({k: v for k, v in row.items() if k != 'ops'})}", flush=True)

    table = []
    for r in rows:
        if "error" in r:
            table.append((r["joints"], "error: " + r["error"], "", "", "", "", "", "", ""))
            continue
        table.append((r["joints"], f"{r['build_s']:.2f}", f"{r['cold_first_import_solve_s']:.1f}",
                      f"{r['fk_jacobian_s'] * 1e9:.0f}", r["ops"].get("fk_jacobian", "-"),
                      _common.fmt_us(r["solve_median_s"]), _common.fmt_us(r["raw_median_s"]),
                      _common.fmt(r["success_1e-9"]), _common.fmt(r["mean_iterations"])))
    report.line(f"Random standard-DH chains (a, d uniform in +-0.4 / +-0.3 m, alpha uniform in +-pi, revolute "
                f"joints in [-pi, pi]), seed {args.seed}; solve columns: median over {args.solves} random "
                "reachable targets from random starts (robot.ik defaults, tol 1e-10).")
    report.line()
    report.table(["joints", "build s (sympy + codegen)", "cold first import + first solve s (numba compile)",
                  "fk_jacobian ns/call", "fk_jacobian ops (CSE)", "solve median µs (robot.ik)",
                  "solve median µs (raw solve_into)", "success % (1e-9)", "mean iterations"], table)
    by_n = {r["joints"]: r for r in rows if "error" not in r}
    for n, limit in ((7, 5.0), (12, 30.0)):
        if n in by_n:
            b = by_n[n]["build_s"]
            report.line(f"- target: build of a {n}-joint arm <= {limit:.0f} s: measured {b:.2f} s "
                        f"({'met' if b <= limit else 'NOT met'})")
    if skipped:
        report.line(f"- skipped for the time budget: {skipped} joints")
    report.line("- build runs in a fresh process (sympy's caches start empty); the import of ikgen.api is not in "
                "the build column. The cold column is import of the generated module + the first robot.ik, "
                "with an empty NUMBA_CACHE_DIR (compiles the solve entry point and ikgen's small helpers).")
    info = _common.machine_info()
    for line in _common.machine_lines(info):
        report.line(line)
    report.line(f"- wall time of the script: {time.perf_counter() - t_start:.0f} s")
    report.save({"benchmark": "scaling", "argv": sys.argv[1:], "seed": args.seed, "solves": args.solves,
                 "machine": info, "rows": rows, "skipped": skipped}, args.out)


if __name__ == "__main__":
    main()
