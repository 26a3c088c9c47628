"""Closed-form starts (analysis/closed_form.py, runtime/closed_form.py): which arms get one, that the
subproblems solve their equations, that every answer the closed form gives is an exact IK
answer (checked with the module's own FK, an independent path), that the start is the answer
nearest q0, and that the facade then needs no iteration while a masked target still solves
numerically."""
from __future__ import annotations

import math

import numpy as np
import pytest
from tests.helpers import ROBOTS

from generated import iiwa14, panda_urdf, planar2r, puma560, scara, stanford, ur5, ur5_urdf
from ikgen import api
from ikgen.analysis.closed_form import closed_form
from ikgen.codegen.kernels import plan_kernels
from ikgen.runtime import closed_form as runtime_closed_form
from ikgen.runtime import subproblems
from ikgen.runtime.layout import CLOSED_FORM_MAX_ANSWERS, CLOSED_FORM_WORK
from ikgen.runtime.lie import rotation_error
from ikgen.symbolic.model import build_model

UR5S = [ur5, ur5_urdf]


def _rot(k, t):
    k = np.asarray(k, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(t) * K + (1.0 - math.cos(t)) * (K @ K)


def _angles(c, s, count):
    return [math.atan2(s[i], c[i]) for i in range(count)]


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def test_the_ur_family_gets_the_closed_form_and_other_arms_do_not():
    assert [m.CLOSED_FORM for m in UR5S] == ["three_parallel", "three_parallel"]
    for module in (iiwa14, panda_urdf, planar2r, scara):  # 7 joints, fewer than 6, ...
        assert module.CLOSED_FORM is None and module.CLOSED_FORM_GEOMETRY.shape == (0,)
    for module in (puma560, stanford):  # spherical wrists: their own families (test_families.py)
        assert module.CLOSED_FORM.startswith("spherical")


def test_a_ur_like_arm_whose_last_axes_do_not_meet_gets_no_closed_form(tmp_path):
    """The same DH table with a = 0.05 m on joint 5: axes 5 and 6 no longer meet."""
    with open(f"{ROBOTS}/ur5.yaml", encoding="utf-8") as fh:
        text = fh.read()
    text = text.replace("{name: wrist_2,       a: 0,", "{name: wrist_2,       a: 0.05,")
    path = tmp_path / "ur5_offset.yaml"
    path.write_text(text.replace("name: ur5\n", "name: ur5_offset\n", 1))
    spec = api.read_spec(str(path))
    model = build_model(spec)
    assert closed_form(spec, plan_kernels(model)[0]) == (None, [])
    base = api.read_spec(f"{ROBOTS}/ur5.yaml")
    assert closed_form(base, plan_kernels(build_model(base))[0])[0] == "three_parallel"


def test_subproblems_solve_their_equations(rng):
    for _ in range(200):
        k, p, h = _unit(rng), rng.normal(size=3), rng.normal(size=3)
        t = rng.uniform(-math.pi, math.pi)
        # sp1: the turn of p onto rot(k, t) p
        c, s = subproblems.sp1(tuple(k), tuple(p), tuple(_rot(k, t) @ p))
        assert abs(math.atan2(s, c) - t) < 1e-9 or abs(abs(math.atan2(s, c) - t) - 2 * math.pi) < 1e-9
        # sp4: h . rot(k, t) p = d has t among its answers, and every answer solves it
        d = float(h @ _rot(k, t) @ p)
        c1, s1, c2, s2, count, exact = subproblems.sp4(tuple(h), tuple(k), tuple(p), d)
        assert exact and count in (1, 2)
        answers = _angles((c1, c2), (s1, s2), count)
        assert all(abs(h @ _rot(k, a) @ p - d) < 1e-9 for a in answers)
        assert min(abs(math.remainder(a - t, 2 * math.pi)) for a in answers) < 1e-6
        # sp3: |rot(k, t) p1 - p2| = d likewise
        p2 = rng.normal(size=3)
        d3 = float(np.linalg.norm(_rot(k, t) @ p - p2))
        c1, s1, c2, s2, count, exact = subproblems.sp3(tuple(k), tuple(p), tuple(p2), d3)
        answers = _angles((c1, c2), (s1, s2), count)
        assert exact and all(abs(np.linalg.norm(_rot(k, a) @ p - p2) - d3) < 1e-9 for a in answers)
    # out of reach: one least-squares answer, flagged inexact
    c1, s1, _, _, count, exact = subproblems.sp4((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), 2.0)
    assert count == 1 and not exact and abs(math.atan2(s1, c1)) < 1e-12


def _seed(module, target, q0):
    q = np.full(6, np.nan)
    work = np.zeros(CLOSED_FORM_WORK)
    found = runtime_closed_form.three_parallel_seed(module.CLOSED_FORM_GEOMETRY, target, q0, 6, module.Q_LOWER,
                                                    module.Q_UPPER, module.CONTINUOUS, q, work)
    return found, q, work


@pytest.mark.parametrize("module", UR5S, ids=lambda m: m.NAME)
@pytest.mark.slow
def test_every_closed_form_answer_reaches_the_pose_and_the_start_is_the_nearest(module, rng):
    robot = module.robot
    counts = set()
    for _ in range(100):
        q_true = robot.random_q(rng)
        target = robot.fk(q_true)
        q0 = robot.random_q(rng)
        found, q, work = _seed(module, target, q0)
        assert found and robot.within_limits(q)
        q_all, exact_all = np.full((CLOSED_FORM_MAX_ANSWERS, 6), np.nan), np.zeros(CLOSED_FORM_MAX_ANSWERS)
        count = runtime_closed_form.three_parallel_all(module.CLOSED_FORM_GEOMETRY, target, q_all, exact_all)
        exact = q_all[:count][exact_all[:count] == 1.0]  # 2-8 real answers (an elbow may not reach for some q1, q5)
        assert len(exact) in (2, 4, 6, 8)
        assert np.all(np.abs(exact) <= math.pi)
        counts.add(len(exact))
        poses = []
        for qa in exact:
            T = robot.fk(qa)
            assert np.abs(T[:3, 3] - target[:3, 3]).max() < 1e-9 and rotation_error(target[:3, :3], T[:3, :3]) < 1e-9
            poses.append(qa)
        # distinct configurations (modulo a turn), one of them q_true's
        wrapped = [np.round(np.remainder(p + math.pi, 2 * math.pi), 6) for p in poses]
        assert len({tuple(w) for w in wrapped}) == len(exact)
        assert min(np.abs(np.remainder(p - q_true + math.pi, 2 * math.pi) - math.pi).max() for p in poses) < 1e-6
        # the start: the answer with the least sum of 1 - cos(q - q0), turned nearest q0
        dist = [np.sum(1 - np.cos(p - q0)) for p in poses]
        best = poses[int(np.argmin(dist))]
        assert np.abs(np.remainder(q - best + math.pi, 2 * math.pi) - math.pi).max() < 1e-9
        for turn in (-2 * math.pi, 2 * math.pi):  # no other turn within the limits is nearer q0
            other = q + turn
            inside = (other >= module.Q_LOWER) & (other <= module.Q_UPPER)
            assert np.all(~inside | (np.abs(q - q0) <= np.abs(other - q0) + 1e-12))
        T = robot.fk(q)
        assert np.abs(T - target).max() < 1e-9
    assert 8 in counts and len(counts) > 1  # poses with all 8 answers and with fewer were met


@pytest.mark.slow  # compiles the UR5's closed-form seed
def test_from_a_true_answer_the_closed_form_returns_it(rng):
    robot = ur5_urdf.robot
    for _ in range(50):
        q_true = robot.random_q(rng)
        found, q, _ = _seed(ur5_urdf, robot.fk(q_true), q_true)
        assert found and np.abs(q - q_true).max() < 1e-7


@pytest.mark.slow
@pytest.mark.parametrize("module", UR5S, ids=lambda m: m.NAME)
def test_ik_confirms_the_closed_form_without_iterating_and_can_do_without_it(module, rng):
    robot = module.robot
    iterations = []
    for _ in range(200):
        target = robot.fk(robot.random_q(rng))
        q0 = robot.random_q(rng)
        for use in (True, False):
            result = robot.ik(target, q0=q0, closed_form=use)
            T = robot.fk(result.q)
            assert result.converged and robot.within_limits(result.q)
            assert np.abs(T[:3, 3] - target[:3, 3]).max() < 1e-9 and rotation_error(target[:3, :3], T[:3, :3]) < 1e-9
            if use:
                assert result.iterations == 0 and result.restarts == 0
            else:
                iterations.append(result.iterations)
    assert np.mean(iterations) > 3  # the numeric path really ran
    if module is ur5:  # the batch kernel takes the same start (one parallel compile: the DH file's)
        batch = robot.ik_batch(np.array([robot.fk(robot.random_q(rng)) for _ in range(64)]))
        assert batch.converged.all() and (batch.iterations == 0).all()


@pytest.mark.slow
def test_a_masked_target_and_hard_poses_still_solve(rng):
    robot = ur5_urdf.robot
    # position only: the closed form needs the full pose, the numeric loop solves it
    p = robot.fk(robot.random_q(rng))[:3, 3]
    result = robot.ik(p)
    assert result.converged and np.abs(robot.fk(result.q)[:3, 3] - p).max() < 1e-9
    # a wrist singularity (q5 = 0: axes 4 and 6 line up) and a stretched arm (elbow at 0)
    for q_true in ([0.3, -1.2, 0.9, -0.4, 0.0, 0.7], [1.0, -0.5, 0.0, 0.8, 1.2, -0.3]):
        target = robot.fk(np.array(q_true))
        result = robot.ik(target, q0=np.zeros(6))
        T = robot.fk(result.q)
        assert result.converged and np.abs(T - target).max() < 1e-9
    # out of reach: no NaN, the nearest pose found, not converged
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    result = robot.ik(far, max_restarts=3)
    assert not result.converged and np.all(np.isfinite(result.q)) and robot.within_limits(result.q)
    assert 1.9 < result.position_error < 2.5


@pytest.mark.slow  # compiles the UR family's seed and complete set (~17 s from a cold cache)
@pytest.mark.parametrize("q5", [0.0, 1e-12, 1e-9, -1e-9, 1e-7, 1e-4, 0.02, 0.05, math.pi, math.pi - 1e-9])
def test_the_closed_form_is_exact_at_and_near_the_wrist_singularity(q5):
    """q5 = 0 or pi lines axis 6 up with axes 2-4: q6 and q2 + q3 + q4 then share one turn, and
    the angle of q2 + q3 + q4 comes from the turn of a vector normal to h (the other way fails
    there); 0.05 rad is past the switch. Near it q5 comes from the half-angle form and q6 from
    the parts normal to axis 6 (sp1): every answer exact to rounding, not to ~q5."""
    robot = ur5_urdf.robot
    target = robot.fk(np.array([0.3, -1.2, 0.9, -0.4, q5, 0.7]))
    found, q, _ = _seed(ur5_urdf, target, np.zeros(6))
    assert found and np.abs(robot.fk(q) - target).max() < 1e-13
    q_all, exact_all = np.zeros((CLOSED_FORM_MAX_ANSWERS, 6)), np.zeros(CLOSED_FORM_MAX_ANSWERS)
    count = runtime_closed_form.three_parallel_all(ur5_urdf.CLOSED_FORM_GEOMETRY, target, q_all, exact_all)
    assert count >= 2
    for qa in q_all[:count][exact_all[:count] == 1.0]:
        assert np.abs(robot.fk(qa) - target).max() < 1e-13


@pytest.mark.slow  # compiles the UR5's solver
def test_near_the_wrist_singularity_ik_needs_no_iteration(rng):
    """The loop confirms the closed form's answer as it is (0 iterations) at q5 ~ 1e-9, where an
    answer exact only to ~q5 made it iterate ~20 times."""
    robot = ur5_urdf.robot
    for q5 in (1e-9, -1e-9, 1e-7, 1e-11):
        q_true = np.array([0.3, -1.2, 0.9, -0.4, q5, 0.7])
        for _ in range(20):
            target = robot.fk(q_true + np.concatenate([rng.normal(scale=0.3, size=4), [0.0], rng.normal(scale=0.3, size=1)]))
            result = robot.ik(target, q0=robot.random_q(rng))
            assert result.converged and result.iterations == 0
            assert np.abs(robot.fk(result.q) - target).max() < 1e-12


def test_without_an_answer_within_the_limits_there_is_no_closed_form_start(rng):
    """Limits that no answer fits (a 0.02 rad box around a q0 far from every answer): False (the
    loop then starts from q0 again)."""
    robot = ur5_urdf.robot
    q_true = np.array([0.4, -1.0, 1.3, -0.6, 0.9, 0.2])
    q0 = q_true + 1.0
    q = np.full(6, np.nan)
    work = np.zeros(CLOSED_FORM_WORK)
    found = runtime_closed_form.three_parallel_seed(ur5_urdf.CLOSED_FORM_GEOMETRY, robot.fk(q_true), q0, 6, q0 - 0.01,
                                                    q0 + 0.01, ur5_urdf.CONTINUOUS, q, work)
    assert not found
    found, q, _ = _seed(ur5_urdf, robot.fk(q_true), q0)  # the module's own limits: found
    assert found and np.abs(robot.fk(q) - robot.fk(q_true)).max() < 1e-9
