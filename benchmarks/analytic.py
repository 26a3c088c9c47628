"""ikgen's ik and ik_all against the analytic peers EAIK and ik-geo, on the same arms.

    python benchmarks/analytic.py [N] [--arms ur5,puma560,kr6r900,general6r,panda_q7] [--out DIR]

ikgen's rows: ``ik_all`` (the call and the read of its ``q`` array), ``all_solver``
(robot.all_solver(): the same call with its settings bound, and ``q``), ``all_solver.into`` (the
answers written into a caller's array, only the count returned), ik_all as a list of IKResult
objects, and ``ik`` (one answer). An arm's methods are timed in turns: the targets in blocks of
25, each method's calls on a block back to back, in an order rotated from block to block (the
shared machine's load drifts; a call between other methods' calls runs with cold caches, which
``benchmarks/ik.py``'s interleaved protocol measures).
Per arm and method: median and p95 microseconds per call from Python, answers per call, the
share of targets where the method returned the complete set (against the reference: the union
of every method's answers that an independent numpy DH product confirms to 1e-9 and that lie
within the limits, modulo turns), and the worst error of a returned answer by that same FK.

Each peer is built from ikgen's own axes and points (product of exponentials at q = 0, taken
from the Jacobian), its FK checked against ikgen's first (a peer whose FK disagrees is left
out of that arm, and the table says so). Conventions: ik-geo reads a rotation as nested
columns and wants axis points at the meeting points of intersecting axes (moved there here);
EAIK's HP robot has the tool rotation identity at q = 0, so its targets are T R_M^T.
The Panda row locks joint 7 (ikgen ``free=``, EAIK ``fixed_axes``: its fwdKin and IK take and
return all 7 joints, the fixed one relative to the reference configuration); ik-geo has no fixed axis.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from _common import RESULTS, ROOT, machine_info  # noqa: E402  (pins BLAS threads before numpy)

import numpy as np  # noqa: E402

sys.path.insert(0, str(ROOT))
TWO_PI = 2 * math.pi
DEG = math.pi / 180
# standard DH tables (a, alpha, d) of the arms, from their robot files: the independent FK
DH = {
    "ur5": [(0, math.pi / 2, 0.089159), (-0.425, 0, 0), (-0.39225, 0, 0), (0, math.pi / 2, 0.10915),
            (0, -math.pi / 2, 0.09465), (0, 0, 0.0823)],
    "puma560": [(0, math.pi / 2, 0), (0.4318, 0, 0), (0.0203, -math.pi / 2, 0.15005), (0, math.pi / 2, 0.4318),
                (0, -math.pi / 2, 0), (0, 0, 0)],
    "kr6r900": [(0.025, -math.pi / 2, 0.4), (0.455, 0, 0), (0.035, -math.pi / 2, 0), (0, math.pi / 2, 0.42),
                (0, -math.pi / 2, 0), (0, 0, 0.08)],
    "general6r": [(0.12, 1.2, 0.30), (0.40, 0.3, 0.05), (0.05, -1.0, 0.10), (0.03, 0.8, 0.35), (0.02, -1.3, 0.04),
                  (0.01, 0.5, 0.08)],
}
PANDA_MDH = [(0, 0, 0.333), (0, -math.pi / 2, 0), (0, math.pi / 2, 0.316), (0.0825, math.pi / 2, 0),
             (-0.0825, -math.pi / 2, 0.384), (0, math.pi / 2, 0), (0.088, math.pi / 2, 0)]


def dh_fk(table, q):
    T = np.eye(4)
    for (a, alpha, d), t in zip(table, q):
        ct, st, ca, sa = math.cos(t), math.sin(t), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    return T


def panda_fk(q):
    T = np.eye(4)
    for (a, alpha, d), t in zip(PANDA_MDH, q):
        ct, st, ca, sa = math.cos(t), math.sin(t), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -d * sa], [st * sa, ct * sa, ca, d * ca], [0, 0, 0, 1]])
    tool = np.eye(4)
    tool[2, 3] = 0.107
    return T @ tool


def pose_error(T, target):
    R = T[:3, :3].T @ target[:3, :3]
    skew = 0.5 * math.sqrt((R[2, 1] - R[1, 2]) ** 2 + (R[0, 2] - R[2, 0]) ** 2 + (R[1, 0] - R[0, 1]) ** 2)
    return max(float(np.linalg.norm(T[:3, 3] - target[:3, 3])), math.atan2(skew, 0.5 * (np.trace(R) - 1.0)))


def axes_points(robot, q_ref):
    """(H (k, 3), P (k + 1, 3), M (4, 4)): the revolute axes, IK-Geo's offsets between axis points
    (moved to the meeting point of consecutive axes that intersect) and the pose at q_ref."""
    J = robot.jacobian(q_ref)
    M = robot.fk(q_ref)
    H = J[3:].T.copy()
    pts = np.array([M[:3, 3] - np.cross(J[:3, i], J[3:, i]) for i in range(robot.dof)])
    for i in range(robot.dof - 1):  # intersecting neighbours: both points to the meeting point
        n = np.cross(H[i], H[i + 1])
        if np.linalg.norm(n) < 1e-9:
            continue
        d = pts[i + 1] - pts[i]
        if abs(d @ n) / np.linalg.norm(n) > 1e-9:
            continue
        A = np.array([H[i], -H[i + 1]]).T
        s = np.linalg.lstsq(A, d, rcond=None)[0]
        meet = pts[i] + s[0] * H[i]
        pts[i] = meet if i == 0 or not np.allclose(pts[i], pts[i - 1]) else pts[i]
        pts[i + 1] = meet
    P = np.vstack([pts[0], np.diff(pts, axis=0), M[:3, 3] - pts[-1]])
    return H, P, M


def _with_locked(q, free_j, value):
    """A peer's answer as the arm's joint vector: the locked joint at its value (EAIK returns it
    as one of the joints, relative to the reference; a 6-vector gets it inserted)."""
    if free_j is None:
        return q
    if len(q) > free_j and len(q) == len(PANDA_MDH):
        q = q.copy()
        q[free_j] = value
        return q
    return np.insert(q, free_j, value)


def timed(methods, targets, block=25):
    """{name: (median us, p95 us, outputs)} of methods [(name, fn)], timed in turns: the targets in
    blocks of ``block``, each method's calls on one block back to back (a tight loop, as a caller
    solving many targets runs), the methods' order rotated from block to block, so that a drift of
    the shared machine's load reaches every method alike. Each fn is called once first (compiling
    or warming it), untimed."""
    for _, fn in methods:
        fn(targets[0])
    times = {name: [None] * len(targets) for name, _ in methods}
    outs = {name: [None] * len(targets) for name, _ in methods}
    clock = time.perf_counter
    for b, lo in enumerate(range(0, len(targets), block)):
        r = b % len(methods)
        for name, fn in methods[r:] + methods[:r]:
            t_name, o_name = times[name], outs[name]
            for k in range(lo, min(lo + block, len(targets))):
                T = targets[k]
                t0 = clock()
                out = fn(T)
                t1 = clock()
                t_name[k] = t1 - t0
                o_name[k] = out
    result = {}
    for name, _ in methods:
        us = np.array(times[name]) * 1e6
        result[name] = (float(np.median(us)), float(np.percentile(us, 95)), outs[name])
    return result


def into_limits(q, lower, upper):
    """q moved by turns into the limits, or None."""
    q = np.array(q, dtype=float)
    for i in range(len(q)):
        if q[i] < lower[i]:
            q[i] += TWO_PI * math.ceil((lower[i] - q[i]) / TWO_PI)
        elif q[i] > upper[i]:
            q[i] -= TWO_PI * math.ceil((q[i] - upper[i]) / TWO_PI)
        if not (lower[i] - 1e-12 <= q[i] <= upper[i] + 1e-12):
            return None
    return q


def distinct(sets):
    out = []
    for q in sets:
        if all(np.abs((q - o + math.pi) % TWO_PI - math.pi).max() > 1e-6 for o in out):
            out.append(q)
    return out


def run_arm(name, count, rng):
    import ikgen

    if name == "panda_q7":
        from generated import panda as module

        robot, fk, free_j = module.robot, panda_fk, 6
    elif name in ("ur5", "puma560"):
        robot = __import__(f"generated.{name}", fromlist=["robot"]).robot
        fk, free_j = (lambda q, t=DH[name]: dh_fk(t, q)), None
    else:
        robot = ikgen.load(Path(__file__).parent / "robots" / f"{name}.yaml")
        fk, free_j = (lambda q, t=DH[name]: dh_fk(t, q)), None
    lower, upper = robot.lower, robot.upper
    qs = [robot.random_q(rng) for _ in range(count)]
    value = None if free_j is None else 0.3  # the locked joint's value (the peers' answers get it back)
    if free_j is not None:
        for q in qs:
            q[free_j] = value
    targets = [fk(q) for q in qs]
    assert max(pose_error(robot.fk(q), T) for q, T in zip(qs[:20], targets[:20])) < 1e-12, "ikgen FK != DH FK"
    rows, answers = [], {}
    methods = []  # (name, fn(target), answers of its output): timed together, in turns
    free = None if free_j is None else {robot.joint_names[free_j]: value}
    print(f"{name}: peers", flush=True)
    # the peers, from ikgen's axes (zero configuration; the locked joint at its value)
    q_ref = np.zeros(robot.dof)
    if free_j is not None:
        q_ref[free_j] = value
    H, P, M = axes_points(robot, q_ref)
    RM = M[:3, :3]
    notes = []
    keep = [i for i in range(robot.dof) if i != free_j]
    try:
        import eaik.IK_HP as eaik_hp

        if free_j is None:
            peer = eaik_hp.HPRobot(H, P)
        else:
            peer = eaik_hp.HPRobot(H, P, fixed_axes=[(free_j, 0.0)])
        if not peer.hasKnownDecomposition():
            notes.append(f"EAIK: no decomposition for {name} ({peer.getKinematicFamily()})")
        else:
            qt = qs[0]
            # with a fixed axis EAIK still takes and returns every joint, the fixed one at its
            # value relative to the reference configuration (0 here: the axes are taken there)
            Tp = peer.fwdKin(qt if free_j is None else np.insert(qt[keep], free_j, 0.0))
            Tp = np.array(Tp) @ np.block([[RM, np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]])
            if pose_error(Tp, targets[0]) > 1e-9:
                notes.append(f"EAIK: FK differs from ikgen's by {pose_error(Tp, targets[0]):.2e}; left out")
            else:
                def eaik_call(T, peer=peer):
                    Tt = T.copy()
                    Tt[:3, :3] = T[:3, :3] @ RM.T
                    return peer.IK(Tt)

                def eaik_answers(o):
                    return [_with_locked(np.asarray(x), free_j, value) for x, ls in zip(o.Q, o.is_LS) if not ls]

                methods.append(("EAIK", eaik_call, eaik_answers))
    except Exception as exc:  # a peer that fails to build is reported, not fatal
        notes.append(f"EAIK: {type(exc).__name__}: {exc}")
    if free_j is None:
        try:
            import ik_geo

            family = {"ur5": "three_parallel_two_intersecting", "puma560": "spherical_two_parallel",
                      "kr6r900": "spherical_two_parallel", "general6r": "gen_six_dof"}[name]
            peer = getattr(ik_geo.Robot, family)(H.tolist(), P.tolist())  # 6 axes, 7 offsets; rotations as nested columns
            R0, t0 = peer.forward_kinematics(list(qs[0]))
            Tp = np.eye(4)
            Tp[:3, :3] = np.array(R0).T @ RM if np.array(R0).shape == (3, 3) else np.eye(3)
            Tp[:3, 3] = t0
            err = pose_error(Tp, targets[0])
            if err > 1e-9:  # rows, not columns?
                Tp[:3, :3] = np.array(R0) @ RM
                err = pose_error(Tp, targets[0])
                transpose = False
            else:
                transpose = True
            if err > 1e-9:
                notes.append(f"ik-geo: FK differs from ikgen's by {err:.2e}; left out")
            else:
                def geo_call(T, peer=peer, transpose=transpose):
                    R = T[:3, :3] @ RM.T
                    return peer.get_ik((R.T if transpose else R).tolist(), T[:3, 3].tolist())

                methods.append(("ik-geo", geo_call, lambda o: [np.asarray(x) for x, ls in o if not ls]))
        except Exception as exc:
            notes.append(f"ik-geo: {type(exc).__name__}: {exc}")
    # ikgen (the first calls compile). The ik_all rows time the call and the read of its q array
    # (the peers' calls return their answers as Python objects)
    print(f"{name}: ikgen (compiling)", flush=True)
    robot.ik_all(targets[0], free=free)
    robot.ik(targets[0])
    methods.append(("ikgen ik_all", lambda T: robot.ik_all(T, free=free).q, list))
    if free is None:  # ik_all with its settings bound: the call, and into a caller's array
        solver = robot.all_solver()
        methods.append(("ikgen all_solver", lambda T: solver(T).q, list))
        out = np.empty((64, robot.dof))
        methods.append(("ikgen all_solver.into", lambda T: solver.into(T, None, out),
                        None))  # answers: out's rows, re-read below
    q0 = robot.default_q0
    methods.append(("ikgen ik", lambda T: robot.ik(T, q0), lambda r: [r.q] if r.converged else []))
    methods.append(("ikgen ik_all as a list", lambda T: list(robot.ik_all(T, free=free)),  # as IKResult objects
                    lambda o: [r.q for r in o]))
    print(f"{name}: timing {len(methods)} methods in turns", flush=True)
    results = timed([(method, fn) for method, fn, _ in methods], targets)
    for method, _, answers_of in methods:
        med, p95, outs = results[method]
        if answers_of is None:
            answers[method] = [list(out[:solver.into(T, None, out)].copy()) for T in targets]
        else:
            answers[method] = [answers_of(o) for o in outs]
        rows.append([method, med, p95, outs])
    # reference: every method's verified answers within the limits, modulo turns (with a locked
    # joint, only those that hold it at its value: ikgen ik's redundant answer moves it)
    reference = []
    for k, T in enumerate(targets):
        pool = []
        for method in answers:
            for q in answers[method][k]:
                q = into_limits(q, lower, upper)
                if q is not None and pose_error(fk(q), T) < 1e-9 and (
                        free_j is None or abs(q[free_j] - value) < 1e-9):
                    pool.append(q)
        reference.append(distinct(pool))
    table = []
    for method, med, p95, _ in rows:
        found, complete, worst, per_call = 0, 0, 0.0, []
        for k, T in enumerate(targets):
            sols = answers[method][k]
            per_call.append(len(sols))
            for q in sols:
                worst = max(worst, pose_error(fk(np.asarray(q)), T))
            mine = distinct([x for x in (into_limits(q, lower, upper) for q in sols) if x is not None
                             and pose_error(fk(x), T) < 1e-9])
            complete += len(mine) >= len(reference[k])
            found += len(mine)
        table.append((name, method, med, p95, float(np.mean(per_call)), 100.0 * complete / count,
                      sum(len(r) for r in reference) / count, worst))
    return table, notes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("count", nargs="?", type=int, default=1000)
    ap.add_argument("--arms", default="ur5,puma560,kr6r900,general6r,panda_q7")
    ap.add_argument("--out", default=str(RESULTS))
    args = ap.parse_args(argv)
    rng = np.random.default_rng(2026)
    lines = ["| arm | method | median us | p95 us | answers/call | complete % | reference answers/target | worst FK error |",
             "|---|---|---|---|---|---|---|---|"]
    all_notes = []
    for arm in args.arms.split(","):
        table, notes = run_arm(arm, args.count, rng)
        for row in table:
            lines.append(f"| {row[0]} | {row[1]} | {row[2]:.1f} | {row[3]:.1f} | {row[4]:.2f} | {row[5]:.1f} | "
                         f"{row[6]:.2f} | {row[7]:.1e} |")
        all_notes += notes
        print("\n".join(lines[-len(table):]), flush=True)
    info = machine_info()
    text = ("# ik and ik_all against EAIK and ik-geo\n\n"
            f"`python benchmarks/analytic.py {args.count}` ({args.count} random targets within the limits per arm)\n\n"
            + "\n".join(lines) + "\n\n" + "\n".join(f"- {n}" for n in all_notes) + "\n\n"
            + "Machine: " + ", ".join(f"{k}: {v}" for k, v in info.items()) + "\n")
    Path(args.out).mkdir(parents=True, exist_ok=True)
    (Path(args.out) / "analytic.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
