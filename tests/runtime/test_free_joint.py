"""The free-joint closed form of the 7-DOF arms: a joint locked at v leaves a 6-joint chain of an
exact family, classified at build time, solved at run time with its geometry packed at v.

Judged by independent means: every answer's FK by a numpy DH product written from the robot
file (tests/runtime/ik_all_reference.py, no ikgen code), the locked joint exactly v, and the
number of answers against a dense random-start numeric search of the locked problem (which
knows nothing of the closed form). The build-time tables and the locked chain's algebra are
checked in numpy (fast); whatever compiles an arm's solver is slow."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from ikgen.analysis import families
from ikgen.analysis.closed_form import poe_fk
from ikgen.analysis.free_joint import locked_chain
from ikgen.runtime.family_geometry import mirror_chain, pack_geometry
from ikgen.runtime.layout import FREE_KINDS, free_geometry_size
from tests.runtime.ik_all_reference import iiwa_fk, panda_fk, pose_error

TWO_PI = 2 * math.pi
SAME = 1e-5  # rad: near a singularity a converged answer is only this exact, so two answers closer are one
APART = 1e-2  # rad: a search answer this far from every ik_all answer is one ik_all lacks
CASES = [("panda", "panda_joint7", "spherical_two_intersecting_mirrored"),
         ("iiwa14", "A3", "spherical_two_intersecting"),
         ("iiwa14", "A7", "spherical_two_intersecting_mirrored")]
FK = {"panda": panda_fk, "iiwa14": iiwa_fk}


def _module(name):
    import importlib

    return importlib.import_module(f"generated.{name}")


def _wrapped(d):
    return (np.asarray(d) + math.pi) % TWO_PI - math.pi


def _poe(module):
    """(axes (7, 3), points (7, 3), M (4, 4), types) the module's FREE_JOINT_GEOMETRY holds."""
    g, n = module.FREE_JOINT_GEOMETRY, module.DOF
    assert g.shape == (free_geometry_size(n),)
    types = ["prismatic" if p > 0 else "revolute" for p in g[n:2 * n]]
    return g[2 * n:5 * n].reshape(n, 3), g[5 * n:8 * n].reshape(n, 3), g[8 * n:8 * n + 16].reshape(4, 4), types


# -- build time (numpy only) -------------------------------------------------------------------------

def test_the_lockable_joints_and_their_families_are_recorded():
    for name, joint, kind in CASES:
        table = {row[0]: row for row in _module(name).FREE_JOINTS}
        assert table[joint][1] == kind and table[joint][2].startswith("exact")
        g = _module(name).FREE_JOINT_GEOMETRY
        k = _module(name).JOINT_NAMES.index(joint)
        assert FREE_KINDS[int(g[k])] == kind
    assert [row[0] for row in _module("panda").FREE_JOINTS] == ["panda_joint4", "panda_joint5", "panda_joint6",
                                                                "panda_joint7"]
    # the same arm from its URDF: the same joints and families
    assert [row[1:] for row in _module("panda_urdf").FREE_JOINTS] == [row[1:] for row in _module("panda").FREE_JOINTS]
    for six in ("ur5", "puma560", "stanford"):  # 6-joint arms: nothing of this in their modules
        module = _module(six)
        assert not hasattr(module, "FREE_JOINTS") and not hasattr(module, "all_free_into")
    assert not hasattr(_module("gen3_mjcf"), "FREE_JOINTS")  # no spherical wrist or shoulder: no family


def _holds(kind, axes, points, types, M, reach):
    base = kind.removesuffix("_mirrored")
    test = dict(families.EXACT_FAMILIES)[base]
    if kind.endswith("_mirrored"):
        axes, points, _ = mirror_chain(axes, points, M)
        types = types[::-1]
    return test(axes, points, types, reach)


@pytest.mark.parametrize("name, joint, kind", CASES)
def test_the_locked_chain_is_the_arm_and_of_its_family_at_random_values(name, joint, kind):
    """The locked chain's product of exponentials equals the arm's independent DH FK with the joint
    at v, and the recorded family holds on it at random v (not only at the build's values)."""
    module = _module(name)
    axes, points, M, types = _poe(module)
    k = module.JOINT_NAMES.index(joint)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(module.Q_LOWER, module.Q_UPPER)
        h, o, t, Mv = locked_chain(axes, points, types, M, k, q[k])
        rest = np.delete(q, k)
        assert np.abs(poe_fk(h, o, t, Mv, rest) - FK[name](q)).max() < 1e-12
        assert _holds(kind, h, o, t, Mv, module.FREE_JOINT_GEOMETRY[-1])


def test_the_iiwa_family_degenerates_where_axes_2_and_4_line_up():
    """With A3 at 0 the iiwa's A2 and A4 are parallel: its chain is then a spherical_two_parallel
    arm, not the recorded spherical_two_intersecting (the run time reports such a value)."""
    module = _module("iiwa14")
    axes, points, M, types = _poe(module)
    h, o, t, Mv = locked_chain(axes, points, types, M, 2, 0.0)
    assert families.classify(h, o, t, 1.306) == "spherical_two_parallel"
    assert not _holds("spherical_two_intersecting", h, o, t, Mv, 1.306)


# -- the jitted geometry (compiles the run-time packer) ------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("name, joint, kind", CASES)
def test_the_jitted_geometry_is_the_numpy_packing_of_the_locked_chain(name, joint, kind):
    from ikgen.runtime.free_joint import locked_geometry

    module = _module(name)
    axes, points, M, types = _poe(module)
    k = module.JOINT_NAMES.index(joint)
    out, scratch = np.zeros(48), np.zeros(96)
    for v in np.random.default_rng(3).uniform(-3.0, 3.0, 10):
        code, holds = locked_geometry(module.FREE_JOINT_GEOMETRY, 7, k, v, out, scratch)
        h, o, _, Mv = locked_chain(axes, points, types, M, k, v)
        assert FREE_KINDS[code] == kind and holds
        assert np.abs(out - pack_geometry(kind, h, o, Mv)).max() < 1e-12
    assert locked_geometry(module.FREE_JOINT_GEOMETRY, 7, 1, 0.3, out, scratch)[0] == (
        -1 if name == "panda" else int(module.FREE_JOINT_GEOMETRY[1]))


# -- ik_all with a free joint: complete, verified, counted (slow: compiles the arms' solvers) ------------

def _distinct(rows):
    out = []
    for q in rows:
        if not any(np.abs(_wrapped(q - o)).max() < SAME for o in out):
            out.append(q)
    return out


def _search(robot, T, joint, v, starts, rng):
    """The distinct answers a random-start locked search finds: each start one locked DLS solve,
    no restarts, no start table, no closed form (ik_batch)."""
    k = robot.joint_names.index(joint)
    q0s = np.array([robot.random_q(rng) for _ in range(starts)])
    q0s[:, k] = v
    res = robot.ik_batch(np.repeat(T[None], starts, axis=0), q0s, locked={joint: v}, closed_form=False,
                         start_table=False, max_restarts=0, tol=1e-10)
    return _distinct([res.q[i] for i in range(starts) if res.converged[i]])


def _covered(rows, by, tol=SAME):
    return all(any(np.abs(_wrapped(x - y)).max() < tol for y in by) for x in rows)


def _check_answers(robot, fk, s, T, k, v):
    for a in s.q:
        assert a[k] == v and robot.within_limits(a)
        assert pose_error(fk(a), T) < 1e-10


@pytest.mark.slow
@pytest.mark.parametrize("name, joint, kind", CASES)
def test_ik_all_with_a_free_joint_is_every_answer(name, joint, kind):
    """50 targets, v random: for 35 the FK of a draw with the joint at v (reachable), for 15 of an
    unrelated draw (mostly no answer at that v). Every answer by the independent FK to 1e-10, the
    joint exactly v; the set equals the dense search's (400 starts, 4000 more when they differ)."""
    robot = _module(name).robot
    fk = FK[name]
    k = robot.joint_names.index(joint)
    rng = np.random.default_rng(2026)
    answers = empty = 0
    for trial in range(50):
        q = robot.random_q(rng)
        v = float(rng.uniform(robot.lower[k], robot.upper[k]))
        if trial < 35:
            q[k] = v
        T = fk(q)
        s = robot.ik_all(T, free={joint: v}, tol=1e-10)
        _check_answers(robot, fk, s, T, k, v)
        assert s.method == f"free_joint:{joint}:closed_form:{kind}"
        if trial < 35:
            assert s.complete or s.singular
            assert _covered([q], s.q)  # the drawn configuration is among them
        rest = [i for i in range(7) if i != k]
        near_singular = any(np.linalg.cond(robot.jacobian(a)[:, rest]) > 1e8 for a in s.q)
        assert s.singular or not near_singular  # ik_all flags the locked chain's singularity
        if s.singular:  # a continuum meets the target within tol: the search's points scatter along it
            continue
        found = _search(robot, T, joint, v, 400, rng)
        if not (len(found) == len(s) and _covered(found, s.q)):
            found = _distinct(found + _search(robot, T, joint, v, 4000, rng))
        assert _covered(found, s.q, APART), "the search found an answer ik_all lacks"
        assert len(found) == len(s) and _covered(found, s.q), (trial, len(found), len(s))
        answers += len(s)
        empty += len(s) == 0
    assert answers > 100 and empty < 50


@pytest.mark.slow
def test_a_value_where_the_family_degenerates_gives_only_confirmed_answers():
    """iiwa A3 = 0 (A2 and A4 parallel, see above): the answers are still confirmed by FK, the set
    is not called complete, and the drawn configuration is among them."""
    robot = _module("iiwa14").robot
    rng = np.random.default_rng(5)
    for _ in range(10):
        q = robot.random_q(rng)
        q[2] = 0.0
        T = iiwa_fk(q)
        s = robot.ik_all(T, free={"A3": 0.0}, tol=1e-10)
        _check_answers(robot, iiwa_fk, s, T, 2, 0.0)
        assert not s.complete and _covered([q], s.q)
        r = robot.ik(T, robot.random_q(rng), locked={"A3": 0.0})
        assert r.converged and r.q[2] == 0.0 and pose_error(iiwa_fk(r.q), T) < 1e-9


@pytest.mark.slow
def test_free_samples_is_the_union_over_the_sampled_values_and_not_complete():
    robot = _module("panda").robot
    q = robot.random_q(np.random.default_rng(9))
    T = panda_fk(q)
    s = robot.ik_all(T, free={"panda_joint7": None}, free_samples=7, tol=1e-10)
    values = np.linspace(robot.lower[6], robot.upper[6], 7)
    assert not s.complete and s.method.endswith(":closed_form:spherical_two_intersecting_mirrored")
    assert len(s) > 0
    for a in s.q:
        assert np.any(a[6] == values) and pose_error(panda_fk(a), T) < 1e-10
    union = sum(len(robot.ik_all(T, free={"panda_joint7": float(v)}, tol=1e-10)) for v in values)
    assert len(s) == union


@pytest.mark.slow
@pytest.mark.parametrize("name, joint, kind", CASES)
def test_the_compiled_free_joint_call_equals_the_checked_path(name, joint, kind):
    """ik_all(T, free={name: v}) with a pose array and a float value takes one compiled call
    (all_free_at); the checked path (every input converted in Python, then all_free_into) gives
    the same answers, metadata and flags bit for bit, with and without q0; a value given as a
    numpy scalar or a nested target takes the checked path and agrees too."""
    from ikgen.runtime.all_solutions import checked_ik_all

    module = _module(name)
    robot = module.robot
    k = robot.joint_names.index(joint)
    rng = np.random.default_rng(12)
    for t in range(60):
        q = robot.random_q(rng)
        v = float(q[k])
        T = FK[name](q)
        q0 = robot.random_q(rng) if t % 2 else None
        fast = robot.ik_all(T, q0=q0, free={joint: v})
        checked = checked_ik_all(robot, T, q0=q0, free={joint: v})
        assert np.array_equal(fast.q, checked.q) and np.array_equal(fast._meta, checked._meta)
        assert (fast.complete, fast.singular, fast.method) == (checked.complete, checked.singular, checked.method)
        assert fast.method == f"free_joint:{joint}:closed_form:{kind}" and len(fast) >= 1
        # each raw answer carries its cosines and sines (the locked joint's too), and the FK from
        # them confirmed every answer without an iteration
        raw, n = robot._all_buffers[-1].raw_q, robot.dof
        assert np.allclose(np.cos(raw[:len(fast), :n]), raw[:len(fast), n:2 * n], rtol=0, atol=1e-12)
        assert np.allclose(np.sin(raw[:len(fast), :n]), raw[:len(fast), 2 * n:], rtol=0, atol=1e-12)
        assert np.all(fast.iterations == 0)
        if t < 5:
            other = robot.ik_all(T.tolist(), q0=q0, free={joint: np.float64(v)})
            assert np.array_equal(other.q, fast.q)


@pytest.mark.slow
def test_ik_all_with_a_free_joint_from_several_threads_at_once():
    robot = _module("iiwa14").robot
    rng = np.random.default_rng(4)
    problems = []
    for _ in range(12):
        q = robot.random_q(rng)
        problems.append((iiwa_fk(q), float(q[6])))
    serial = [robot.ik_all(T, free={"A7": v}).q for T, v in problems]
    out = {}

    def work(i):
        out[i] = [robot.ik_all(T, free={"A7": v}).q for T, v in problems[i:] + problems[:i]]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(4):
        expected = serial[i:] + serial[:i]
        assert all(np.array_equal(a, b) for a, b in zip(out[i], expected))


# -- ik with a locked joint: the free-joint closed form as its start -----------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("name, joint, kind", CASES)
def test_ik_with_a_locked_joint_starts_from_the_closed_form(name, joint, kind):
    """The closed-form start is an exact answer: converged in 0 iterations (a target reachable with
    the joint at v), verified by the independent FK; the bound solver and ik_batch give the same
    answers; numeric starts only (closed_form=False) also converge, in more iterations."""
    robot = _module(name).robot
    fk = FK[name]
    k = robot.joint_names.index(joint)
    rng = np.random.default_rng(11)
    targets, starts, values = [], [], []
    for _ in range(50):
        q = robot.random_q(rng)
        targets.append(fk(q))
        starts.append(robot.random_q(rng))
        values.append(float(q[k]))
    zero = numeric_iterations = 0
    for T, q0, v in zip(targets, starts, values):
        r = robot.ik(T, q0, locked={joint: v})
        assert r.converged and r.q[k] == v and pose_error(fk(r.q), T) < 1e-9
        zero += r.iterations == 0
        assert np.array_equal(robot.solver(locked={joint: v})(T, q0).q, r.q)
        batch = robot.ik_batch(T[None], q0[None], locked={joint: v})
        assert np.array_equal(batch.q[0], r.q)
        plain = robot.ik(T, q0, locked={joint: v}, closed_form=False)
        assert plain.converged and plain.q[k] == v
        numeric_iterations += plain.iterations
    assert zero >= 45 and numeric_iterations > 50 * 3


@pytest.mark.slow
@pytest.mark.parametrize("name", ["panda", "iiwa14"])
def test_a_plain_solve_of_a_7dof_arm_converges_with_or_without_the_closed_form_start(name):
    robot = _module(name).robot
    fk = FK[name]
    rng = np.random.default_rng(13)
    zero = 0
    for _ in range(50):
        T, q0 = fk(robot.random_q(rng)), robot.random_q(rng)
        r = robot.ik(T, q0)
        assert r.converged and pose_error(fk(r.q), T) < 1e-9
        zero += r.iterations == 0
        assert robot.ik(T, q0, closed_form=False).converged
    assert zero >= 5  # the start at q0's value of the start joint is often an answer already


@pytest.mark.slow
def test_a_position_only_target_with_a_free_joint_is_sampled():
    """The closed form needs the full pose: a position target falls back to sampled starts."""
    robot = _module("panda").robot
    q = robot.random_q(np.random.default_rng(21))
    T = panda_fk(q)
    s = robot.ik_all(T[:3, 3], free={"panda_joint7": float(q[6])}, attempts=16)
    assert s.method == "free_joint:panda_joint7" and not s.complete and len(s) >= 1
    for a in s.q:
        assert a[6] == q[6] and np.linalg.norm(panda_fk(a)[:3, 3] - T[:3, 3]) < 1e-9
