"""The free-joint closed form on the 7-DOF arms: ik with one joint locked (closed-form start vs
numeric starts only) and ik_all with a free joint (the locked chain's closed form), judged by an
independent FK (a numpy DH product read from the robot file, not the generated kernels) and, for
ik_all, against a dense random-start search of the locked problem.

Per (robot, locked joint): N problems, target = FK of a configuration q drawn uniformly within
the limits with the joint at v = 0.3 (the target stays reachable), q0 a second draw; the options
bound once (the loop's own cost, as a control loop calls it):
  closed-form start   robot.solver(tol=1e-10, locked={name: v})(T, q0)
  numeric starts      the same with closed_form=False (the locked solve without the free-joint form)
Success: position error < 1e-9 m and rotation angle < 1e-9 rad by the independent FK, within the
limits, the locked joint exactly v. Reported: success, mean iterations, median time per call (us).
The UR5's robot.solver(tol=1e-10, closed_form=False) (numeric starts only) is the reference; all
these rows are timed interleaved (each problem index solved by every row in turn).

ik_all(T, free={name: v}), v = q[k] of each draw: median time per call (us), answers per call, the share marked
complete, and completeness against the dense search: per problem, S random starts within the
limits (the joint held at v), each one locked DLS solve with no restarts, no start table and no
closed form (ik_batch), the converged answers within the limits de-duplicated modulo a turn
(SAME = 1e-5 rad). "singular": the sets with an answer whose Jacobian (the locked column left out)
loses rank: a continuum meets the target within tol there (the search's converged points scatter
along it by up to ~0.03 rad), so those are not compared. Of the others, "same set" counts the
problems where ik_all's answers and the search's are the same set, "missed" those where the search
found an answer farther than APART = 1e-2 rad from every ik_all answer.

    PYTHONPATH=. python benchmarks/free_joint.py [N] [--starts S]
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import _common
import numpy as np
from redundancy import dh_fk_factory, success

import ikgen

ROOT = Path(__file__).resolve().parents[1]
CASES = (("panda", "panda_joint7"), ("iiwa14", "A3"), ("iiwa14", "A7"))
LOCKED_VALUE = 0.3  # the locked value of the ik rows (targets: FK of draws with the joint at it)
SAME = 1e-5  # rad: two answers are one (near a singularity a converged answer is only this exact)
APART = 1e-2  # rad: a search answer this far from every ik_all answer is one ik_all missed


def _wrapped(d):
    return (d + math.pi) % (2 * math.pi) - math.pi


def distinct(rows, tol=SAME):
    out = []
    for q in rows:
        if not any(np.abs(_wrapped(q - o)).max() < tol for o in out):
            out.append(q)
    return out


def same_set(a, b, tol=SAME):
    return len(a) == len(b) and all(any(np.abs(_wrapped(x - y)).max() < tol for y in b) for x in a)


def dense_search(robot, T, name, v, starts, rng):
    """Every distinct answer a dense random-start locked search finds (see the module docstring)."""
    k = robot.joint_names.index(name)
    q0s = np.array([robot.random_q(rng) for _ in range(starts)])
    q0s[:, k] = v
    res = robot.ik_batch(np.repeat(T[None], starts, axis=0), q0s, locked={name: v}, closed_form=False,
                         start_table=False, max_restarts=0, tol=1e-10)
    good = [res.q[i] for i in range(starts) if res.converged[i]]
    return distinct(good)


def _problems(robot, fk, n, k=None, v=LOCKED_VALUE):
    """(targets, starts): FK of draws within the limits (joint k at v), and independent starts."""
    rng = np.random.default_rng(0)
    qs = np.array([robot.random_q(rng) for _ in range(n)])
    if k is not None:
        qs[:, k] = v
    return np.array([fk(q) for q in qs]), np.array([robot.random_q(rng) for _ in range(n)])


def ik_table(robots, n, v=LOCKED_VALUE):
    """Rows (robot, joint, start, success, mean iterations, median us): each locked case with the
    closed-form start and with numeric starts only, and the UR5 with numeric starts only, all
    timed interleaved (problem i of every row, in an order rotating with i, so that load drift
    hits every row alike)."""
    rows = []
    for name, joint in CASES:
        robot, fk = robots[name]
        k = robot.joint_names.index(joint)
        targets, starts = _problems(robot, fk, n, k, v)
        for label, extra in (("closed-form start", {}), ("numeric starts", {"closed_form": False})):
            solver = robot.solver(tol=1e-10, locked={joint: v}, **extra)
            rows.append([name, joint, label, robot, fk, solver, targets, starts, k])
    ur5, fk = robots["ur5"]
    targets, starts = _problems(ur5, fk, n)
    rows.append(["ur5", "-", "none locked, numeric starts", ur5, fk, ur5.solver(tol=1e-10, closed_form=False),
                 targets, starts, None])
    for row in rows:
        row[5](row[6][0], row[7][0])  # compiled before timing
    stats = [([], [], [0]) for _ in rows]
    for i in range(n):
        for j in range(len(rows)):
            r = (i + j) % len(rows)
            name, joint, label, robot, fk, solver, targets, starts, k = rows[r]
            t = time.perf_counter()
            res = solver(targets[i], starts[i])
            stats[r][0].append(time.perf_counter() - t)
            stats[r][1].append(res.iterations)
            stats[r][2][0] += success(robot, fk, targets[i], res.q) and (k is None or res.q[k] == v)
    return [(row[0], row[1], row[2], st[2][0] / n, float(np.mean(st[1])), float(np.median(st[0])) * 1e6)
            for row, st in zip(rows, stats)]


def ik_all_row(robot, fk, name, n, search_starts):
    """ik_all's timing over all problems first (one pass, nothing else between the calls), then
    each set checked and compared with the dense search."""
    rng = np.random.default_rng(1)
    k = robot.joint_names.index(name)
    problems = []
    for _ in range(n):
        q = robot.random_q(rng)
        problems.append((fk(q), float(q[k])))
    robot.ik_all(problems[0][0], free={name: problems[0][1]}, tol=1e-10)
    times, sets = [], []
    for T, v in problems:
        t = time.perf_counter()
        s = robot.ik_all(T, free={name: v}, tol=1e-10)
        times.append(time.perf_counter() - t)
        sets.append(s)
    counts, complete, singular, same, missed, bad = [], 0, 0, 0, 0, 0
    for (T, v), s in zip(problems, sets):
        counts.append(len(s))
        complete += s.complete
        bad += sum(not (success(robot, fk, T, a) and a[k] == v) for a in s.q)
        if s.singular:  # a continuum meets the target there: the search's points scatter along it
            singular += 1
            continue
        found = dense_search(robot, T, name, v, search_starts, rng)
        same += same_set(list(s.q), found)
        missed += any(not any(np.abs(_wrapped(f - a)).max() < APART for a in s.q) for f in found)
    return (float(np.median(times)) * 1e6, float(np.mean(counts)), complete / n, singular, same, missed, bad)


def main():
    args = sys.argv[1:]
    starts = 300
    if "--starts" in args:
        i = args.index("--starts")
        starts = int(args[i + 1])
        del args[i:i + 2]
    n = int(args[0]) if args else 1000
    info = _common.machine_info()
    print("\n".join(_common.machine_lines(info)))
    print(f"N = {n} problems per row; success by independent numpy DH FK at 1e-9; times: median per call")
    print(f"ik with one joint locked at {LOCKED_VALUE} (options bound once)")
    print(f"{'robot':8} {'locked':13} {'start':30} {'success':>8} {'mean iter':>9} {'median us':>10}")
    robots = {}
    for name in ("panda", "iiwa14", "ur5"):
        robot = ikgen.load(str(ROOT / "robots" / f"{name}.yaml"))
        fk = dh_fk_factory(ROOT / "robots" / f"{name}.yaml")
        q = robot.random_q(np.random.default_rng(5))
        assert np.abs(fk(q) - robot.fk(q)).max() < 1e-12, "the numpy DH FK disagrees with the robot's"
        robots[name] = (robot, fk)
    for name, joint, label, ok, it, t in ik_table(robots, n):
        print(f"{name:8} {joint:13} {label:30} {100 * ok:7.1f}% {it:9.2f} {t:10.1f}")
    print(f"\nik_all(T, free={{joint: v}}), N = {n}; dense search: {starts} locked random starts per problem")
    print(f"{'robot':8} {'free':13} {'median us':>10} {'answers':>8} {'complete':>9} {'singular':>8} "
          f"{'same set':>10} {'missed':>7} {'bad':>4}")
    for name, joint in CASES:
        robot, fk = robots[name]
        t, c, comp, sing, same, missed, bad = ik_all_row(robot, fk, joint, n, starts)
        print(f"{name:8} {joint:13} {t:10.1f} {c:8.2f} {100 * comp:8.1f}% {sing:8d} {same:5d}/{n - sing:<4d} "
              f"{missed:7d} {bad:4d}")


if __name__ == "__main__":
    main()
