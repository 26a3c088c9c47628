"""Throughput of robot.ik_batch on the UR5 (URDF, base_link -> tool0) against numba threads and
batch size, and whether the answers depend on the thread count.

Run from the repository root:

    IKGEN_CACHE_DIR=/tmp/ikgen-cache PYTHONPATH=. python benchmarks/batch.py [--sizes 100 1000 10000 100000]
        [--threads 1 2] [--robot robots/ur5_urdf.yaml] [--seed 0] [--out benchmarks/results]

Problems: target = FK of a uniform draw within the limits, start = a second draw (numpy, fixed
seed); the same problems for every thread count. Each (size, threads) is timed with
time.perf_counter around ik_batch (robot defaults, tol 1e-10), repeated (5 times below 10,000
problems, 3 below 100,000, else once) and the median taken. Success is checked independently
(ikgen's FK of the answers, 1e-9 m / 1e-9 rad, within limits) on up to 10,000 answers per size.
Target, reported only: >= 500,000 UR5 solves/s on 2 cores.
Writes benchmarks/results/batch.md and batch.json (or --out DIR).
"""
from __future__ import annotations

import argparse
import sys
import time

import _common
import numba
import numpy as np

import ikgen
from ikgen.runtime.lie import rotation_error

TARGET_RATE = 500_000


def success(robot, targets, q, limit=10_000):
    k = min(limit, len(targets))
    ok = 0
    for T, qi in zip(targets[:k], q[:k]):
        F = robot.fk(qi)
        ok += (np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-9 and rotation_error(T[:3, :3], F[:3, :3]) < 1e-9
               and robot.within_limits(qi))
    return 100.0 * ok / k, k


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[100, 1000, 10000, 100000])
    ap.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--robot", default=str(_common.ROOT / "robots" / "ur5_urdf.yaml"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    report = _common.Report("batch", "Batch throughput: robot.ik_batch")
    robot = ikgen.load(args.robot)
    threads = [t for t in args.threads if 1 <= t <= numba.config.NUMBA_NUM_THREADS]
    dropped = sorted(set(args.threads) - set(threads))
    rng = np.random.default_rng(args.seed)
    biggest = max(args.sizes)
    qt = rng.uniform(robot.lower, robot.upper, size=(biggest, robot.dof))
    starts = rng.uniform(robot.lower, robot.upper, size=(biggest, robot.dof))
    t0 = time.perf_counter()
    targets = np.array([robot.fk(q) for q in qt])
    fk_s = time.perf_counter() - t0
    robot.ik_batch(targets[:8], q0=starts[:8])  # compile / load the parallel entry point outside the count

    rows, data, identical = [], [], {}
    for size in args.sizes:
        T, S = targets[:size], starts[:size]
        reps = 5 if size < 10_000 else 3 if size < 100_000 else 1
        answers = {}
        for th in threads:
            times = []
            for _ in range(reps):
                a = time.perf_counter()
                res = robot.ik_batch(T, q0=S, threads=th)
                times.append(time.perf_counter() - a)
            answers[th] = res
            dt = float(np.median(times))
            rate = size / dt
            ok, checked = success(robot, T, res.q)
            entry = {"size": size, "threads": th, "repeats": reps, "times_s": times, "median_s": dt,
                     "solves_per_s": rate, "us_per_solve_per_thread": dt * th / size * 1e6,
                     "success_1e-9": ok, "checked": checked, "mean_iterations": float(np.mean(res.iterations)),
                     "converged_flag": 100.0 * float(np.mean(res.converged))}
            data.append(entry)
            rows.append((size, th, f"{dt * 1e3:.1f}", f"{rate:,.0f}", f"{entry['us_per_solve_per_thread']:.1f}",
                         f"{ok:.1f} (of {checked})", f"{entry['mean_iterations']:.1f}"))
            print(f"size {size} threads {th}: {rate:,.0f} solves/s", flush=True)
        ref = answers[threads[0]]
        same = all(np.array_equal(ref.q, r.q) and np.array_equal(ref.status, r.status)
                   and np.array_equal(ref.iterations, r.iterations) for r in answers.values())
        identical[size] = bool(same)

    report.line(f"Robot {robot.name} ({robot.dof} joints) from {args.robot.replace(str(_common.ROOT) + '/', '')}; "
                f"targets = FK of uniform draws within limits, starts = independent draws, seed {args.seed}; "
                "robot.ik_batch defaults (dls, tol 1e-10, restarts as robot.ik).")
    report.line()
    report.table(["batch size", "threads", "median ms per batch", "solves/s", "µs per solve per thread",
                  "success % (1e-9, independent)", "mean iterations"], rows)
    report.line("Answers identical between thread counts " + str(threads) + ": " +
                ", ".join(f"size {s}: {'yes' if v else 'NO'}" for s, v in identical.items()))
    report.line()
    best2 = max((d["solves_per_s"] for d in data if d["threads"] == 2), default=None)
    if best2 is not None:
        report.line(f"- target >= {TARGET_RATE:,} UR5 solves/s on 2 cores: best measured with 2 threads "
                    f"{best2:,.0f} solves/s ({100 * best2 / TARGET_RATE:.1f} % of the target; report only)")
    if dropped:
        report.line(f"- thread counts not available here (numba has {numba.config.NUMBA_NUM_THREADS}): {dropped}")
    report.line(f"- FK of the {biggest:,} targets through robot.fk took {fk_s:.2f} s (not in the times)")
    info = _common.machine_info()
    for line in _common.machine_lines(info):
        report.line(line)
    report.line(f"- wall time of the script: {time.perf_counter() - t_start:.0f} s")
    report.save({"benchmark": "batch", "argv": sys.argv[1:], "seed": args.seed, "machine": info,
                 "robot": args.robot, "rows": data, "identical_between_threads": identical,
                 "target_solves_per_s_2_cores": TARGET_RATE}, args.out)


if __name__ == "__main__":
    main()
