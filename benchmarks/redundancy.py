"""Which answer comes back on the 7-DOF arms: the null-space rest / limit-margin refinement,
one locked joint, and what each costs, judged by an independent FK (a numpy DH product read
from the robot file, not the generated kernels).

Per robot (Panda, iiwa14): N problems, target = FK of a configuration drawn uniformly within the
limits, q0 = a second draw, rest = mid-limits; robot.ik(target, q0, tol=1e-10) with
  plain            the defaults
  rest             rest=mid-limits (the default: the pull inside the loop, no refinement)
  rest, 20 evals   the same plus 20 FK + Jacobian evaluations of null-space refinement
  margin           limit_margin=True
  rest+margin      both
  locked           the last joint locked at its value in the drawn configuration (so the target
                   stays reachable)
Success: position error < 1e-9 m and rotation angle < 1e-9 rad by the independent FK, within
limits (and the locked joint exactly its value). Reported: success, median / mean distance
|q - rest| (rad, 2-norm), median / mean smallest limit margin (rad), median solve time (us) of a
solver bound to the options (robot.solver(...), built before the timed call), the rows taking
turns problem by problem. The
UR5's plain median with closed_form=False (numeric starts) is the 6-DOF reference. Last, the
cost of the accept hook on the Panda: the median ik time when accept refuses the first k answers
(k = 0, 1, 3), against plain ik.

    PYTHONPATH=. python benchmarks/redundancy.py [N] [--accept-only]
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import _common
import numpy as np
import yaml

import ikgen
from ikgen.description.expr import evaluate
from ikgen.runtime.lie import rotation_error

ROOT = Path(__file__).resolve().parents[1]
TOL = 1e-9


def _num(v):
    return float(v) if isinstance(v, (int, float)) else evaluate(str(v))


def dh_fk_factory(path):
    """FK (4, 4) of a DH robot file in numpy, independent of the generated kernels."""
    data = yaml.safe_load(Path(path).read_text())
    modified = data.get("convention") == "modified"
    rows = [(_num(j.get("a", 0)), _num(j.get("alpha", 0)), _num(j.get("d", 0)), _num(j.get("theta", 0)))
            for j in data["joints"]]
    tool = np.eye(4)
    if "tool" in data:
        tool[:3, 3] = [_num(v) for v in data["tool"].get("xyz", [0, 0, 0])]
        if "rpy" in data["tool"]:
            r, p, y = (_num(v) for v in data["tool"]["rpy"])
            cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
            tool[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], [-sp, cp * sr, cp * cr]]

    def fk(q):
        T = np.eye(4)
        for (a, alpha, d, theta0), qi in zip(rows, q):
            th = theta0 + qi
            ct, st, ca, sa = math.cos(th), math.sin(th), math.cos(alpha), math.sin(alpha)
            if modified:
                A = np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                              [0, 0, 0, 1]])
            else:
                A = np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d],
                              [0, 0, 0, 1]])
            T = T @ A
        return T @ tool
    return fk


def success(robot, fk, target, q):
    F = fk(q)
    return bool(np.linalg.norm(F[:3, 3] - target[:3, 3]) < TOL and rotation_error(target[:3, :3], F[:3, :3]) < TOL
                and robot.within_limits(q))


def margin(robot, q):
    return float(np.min(np.minimum(q - robot.lower, robot.upper - q)))


def run(robot, fk, n, configs):
    """Rows (label, success, |q-rest| median / mean, margin median / mean, median us) of the
    configs on the same n problems. Each timed call is a solver bound to its options beforehand
    (robot.solver: what a control loop calls), and the configs take turns on every problem, so
    a change of the machine's load falls on all rows alike."""
    rng = np.random.default_rng(0)
    qs = np.array([robot.random_q(rng) for _ in range(n)])
    targets = np.array([fk(q) for q in qs])
    starts = np.array([robot.random_q(rng) for _ in range(n)])
    rest = 0.5 * (robot.lower + robot.upper)
    stats = {label: ([], [], [], []) for label, _ in configs}  # success, distance, margin, time
    for k in range(n):
        for label, make in configs:
            kw = make(robot, qs[k], rest)
            solver = robot.solver(tol=1e-10, **kw)
            solver(targets[k], starts[k])  # a new options object's first call packs it: not timed
            t = time.perf_counter()
            res = solver(targets[k], starts[k])
            elapsed = time.perf_counter() - t
            good = success(robot, fk, targets[k], res.q)
            if "locked" in kw:
                good = good and all(res.q[robot.joint_names.index(j)] == v for j, v in kw["locked"].items())
            ok, dist, marg, times = stats[label]
            ok.append(good)
            dist.append(np.linalg.norm(res.q - rest))
            marg.append(margin(robot, res.q))
            times.append(elapsed)
    return [(label, np.mean(ok), np.median(dist), np.mean(dist), np.median(marg), np.mean(marg),
             np.median(times) * 1e6) for label, (ok, dist, marg, times) in stats.items()]


CONFIGS = [
    ("plain", lambda r, q, rest: {}),
    ("rest", lambda r, q, rest: {"rest": rest}),
    ("rest, 20 refinement evals", lambda r, q, rest: {"rest": rest, "secondary_evals": 20}),
    ("margin", lambda r, q, rest: {"limit_margin": True}),
    ("rest+margin", lambda r, q, rest: {"rest": rest, "limit_margin": True}),
    ("locked (last joint)", lambda r, q, rest: {"locked": {r.joint_names[-1]: float(q[-1])}}),
]


def accept_cost(n):
    """Median ik time on the Panda when accept refuses the first k answers of each solve."""
    robot = ikgen.load(str(ROOT / "robots" / "panda.yaml"))
    rng = np.random.default_rng(1)
    problems = [(robot.fk(robot.random_q(rng)), robot.random_q(rng)) for _ in range(n)]
    plain = []
    for T, q0 in problems:
        t = time.perf_counter()
        robot.ik(T, q0, tol=1e-10)
        plain.append(time.perf_counter() - t)
    base = np.median(plain)
    print(f"accept hook, panda, N = {n}: plain ik median {base * 1e6:.1f} us")
    for k in (0, 1, 3):
        times, ok = [], 0
        for T, q0 in problems:
            seen = []

            def accept(q, seen=seen, k=k):
                seen.append(1)
                return len(seen) > k
            t = time.perf_counter()
            res = robot.ik(T, q0, tol=1e-10, accept=accept)
            times.append(time.perf_counter() - t)
            ok += res.converged
        med = np.median(times)
        print(f"  refuse the first {k}: median {med * 1e6:.1f} us ({med / base:.2f}x plain; "
              f"{(med - base) / max(k, 1) * 1e6:.1f} us per refused answer{'' if k else ', k = 0: the hook alone'}); "
              f"converged {100 * ok / n:.1f}%")


def main():
    n = int(next((a for a in sys.argv[1:] if not a.startswith("-")), 1000))
    info = _common.machine_info()
    print("\n".join(_common.machine_lines(info)))
    if "--accept-only" in sys.argv:
        accept_cost(min(n, 300))
        return
    print(f"N = {n} problems per row; success by independent numpy DH FK at {TOL:g}; times: median per call of "
          "a solver bound to the options (robot.solver), the rows taking turns on each problem")
    print(f"{'robot':8} {'options':20} {'success':>8} {'|q-rest| med':>12} {'mean':>6} {'margin med':>10} "
          f"{'mean':>6} {'median us':>10} {'x plain':>8}")
    for name in ("panda", "iiwa14"):
        robot = ikgen.load(str(ROOT / "robots" / f"{name}.yaml"))
        fk = dh_fk_factory(ROOT / "robots" / f"{name}.yaml")
        q = robot.random_q(np.random.default_rng(5))
        assert np.abs(fk(q) - robot.fk(q)).max() < 1e-12, "the numpy DH FK disagrees with the robot's"
        rows = run(robot, fk, n, CONFIGS)
        plain = rows[0][-1]
        for label, s, dm, da, mm, ma, t in rows:
            print(f"{name:8} {label:20} {100 * s:7.1f}% {dm:12.3f} {da:6.3f} {mm:10.3f} {ma:6.3f} {t:10.1f} "
                  f"{t / plain:8.2f}")
    ur5 = ikgen.load(str(ROOT / "robots" / "ur5.yaml"))
    fk = dh_fk_factory(ROOT / "robots" / "ur5.yaml")
    rows = run(ur5, fk, n, [("plain, numeric starts", lambda r, q, rest: {"closed_form": False})])
    label, s, dm, da, mm, ma, t = rows[0]
    print(f"{'ur5':8} {label:20} {100 * s:7.1f}% {'':>12} {'':>6} {'':>10} {'':>6} {t:10.1f}")
    accept_cost(min(n, 300))


if __name__ == "__main__":
    main()
