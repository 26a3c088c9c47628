"""ik_all: every answer in one compiled call, judged by independent means.

Counts against an independent analytic reference (Hawkins' UR closed form in numpy,
tests/runtime/ik_all_reference.py), every answer by a numpy DH product to 1e-10; the turn
expansion, the ordering by distance to q0, the accept hook, a locked (free) joint on the Panda,
the guarantee that a target ik solves never yields an empty set, and threads."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from ikgen.errors import SolverInputError
from ikgen.runtime.results import AllSolutions
from tests.runtime.ik_all_reference import panda_fk, pose_error, ur5_analytic, ur5_fk

TWO_PI = 2 * math.pi


def _wrapped(d):
    return (d + math.pi) % TWO_PI - math.pi


def _same_set(a, b, tol=1e-6):
    """Two sets of configurations equal modulo turns (as multisets of rows)."""
    if len(a) != len(b):
        return False
    used = set()
    for x in a:
        match = [k for k, y in enumerate(b) if k not in used and np.abs(_wrapped(np.asarray(x) - y)).max() < tol]
        if not match:
            return False
        used.add(match[0])
    return True


# -- the lecture's arm (the fast subset's one solver) ---------------------------------------------

def test_result_is_arrays_and_a_sequence_of_ik_results(planar2r):
    s = planar2r.ik_all([1.0, 1.0])
    assert isinstance(s, AllSolutions) and s.q.shape == (2, 2) and len(s) == 2
    assert not s.complete and s.method == "sampling"  # sampled: no guarantee
    for k, r in enumerate(s):
        assert r.converged and np.array_equal(r.q, s.q[k])
        x = math.cos(r.q[0]) + math.cos(r.q[0] + r.q[1])
        y = math.sin(r.q[0]) + math.sin(r.q[0] + r.q[1])
        assert abs(x - 1.0) < 1e-9 and abs(y - 1.0) < 1e-9
    assert s[0:1][0].q is s.q[0] or np.array_equal(s[0:1][0].q, s.q[0])


def test_answers_sorted_by_the_distance_to_q0(planar2r):
    near_up = np.array([0.1, 1.4])
    for metric in ("max", "l2", [1.0, 5.0]):
        s = planar2r.ik_all([1.0, 1.0], q0=near_up, metric=metric)
        d = np.abs(s.q - near_up)
        w = np.ones(2) if isinstance(metric, str) else np.array(metric)
        expected = np.sqrt((d ** 2).sum(1)) if metric == "l2" else (w * d).max(1)
        assert np.allclose(s.distance, expected) and np.all(np.diff(s.distance) >= 0)
        assert np.abs(s.q[0] - [0.0, math.pi / 2]).max() < 1e-8  # the elbow-up answer is the nearer
    far = planar2r.ik_all([1.0, 1.0], q0=[1.5, -1.5])
    assert np.abs(far.q[0] - [math.pi / 2, -math.pi / 2]).max() < 1e-8


def test_accept_filters_and_a_raising_accept_is_one_clear_error(planar2r):
    s = planar2r.ik_all([1.0, 1.0], accept=lambda q: q[1] > 0)
    assert len(s) == 1 and s.q[0, 1] > 0

    def boom(q):
        raise RuntimeError("collision checker offline")

    with pytest.raises(SolverInputError, match=r"^accept: raised RuntimeError: collision checker offline on answer 0"):
        planar2r.ik_all([1.0, 1.0], accept=boom)
    with pytest.raises(SolverInputError, match="^accept: expected a callable"):
        planar2r.ik_all([1.0, 1.0], accept=3)


@pytest.mark.parametrize("kwargs, message", [
    ({"metric": "manhattan"}, "^metric: expected 'max', 'l2' or 2 per-joint weights"),
    ({"metric": [1.0]}, "^metric: expected 'max', 'l2' or 2 finite per-joint weights"),
    ({"metric": [1.0, -1.0]}, "^metric: expected"),
    ({"turns": "yes"}, "^turns: expected True or False"),
    ({"free": {"elbow": 0.1}}, "^free: unknown joint 'elbow'; the joints are theta1, theta2"),
    ({"free": {"theta2": math.nan}}, "^free: theta2 = nan is not a finite value"),
    ({"free_samples": 3}, "^free_samples: given without free"),
])
def test_bad_requests_are_one_line(planar2r, kwargs, message):
    with pytest.raises(SolverInputError, match=message):
        planar2r.ik_all([1.0, 1.0], **kwargs)


def test_unreachable_target_gives_an_empty_set(planar2r):
    s = planar2r.ik_all([3.0, 0.0])
    assert len(s) == 0 and not s


# -- the UR5: the closed-form path ----------------------------------------------------------------

@pytest.mark.slow
def test_ur5_counts_equal_an_independent_analytic_reference(ur5):
    """200 random targets: the set equals Hawkins' closed form (modulo turns), each answer meets
    the target by an independent DH product to 1e-10, and the set is marked complete."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        T = ur5_fk(ur5.random_q(rng))
        s = ur5.ik_all(T)
        reference = ur5_analytic(T)
        assert _same_set(s.q, reference), (len(s), len(reference))
        assert s.complete and s.method == "closed_form:three_parallel"
        for q in s.q:
            assert pose_error(ur5_fk(q), T) < 1e-10 and ur5.within_limits(q)


@pytest.mark.slow
def test_ur5_turns_lists_every_turn_equivalent_value(ur5):
    rng = np.random.default_rng(8)
    T = ur5_fk(ur5.random_q(rng))
    once = ur5.ik_all(T)
    every = ur5.ik_all(T, turns=True)
    # each joint spans [-2 pi, 2 pi]: every value t in (-pi, pi) has exactly one other turn inside
    assert len(every) == 64 * len(once)
    assert len({tuple(np.round(q, 9)) for q in every.q}) == len(every)  # distinct as values
    for q in every.q:
        assert ur5.within_limits(q) and pose_error(ur5_fk(q), T) < 1e-10
        assert any(np.abs(_wrapped(q - p)).max() < 1e-9 for p in once.q)


@pytest.mark.slow
def test_ur5_representative_turn_is_the_one_nearest_q0(ur5):
    rng = np.random.default_rng(9)
    T = ur5_fk(ur5.random_q(rng))
    q0 = np.full(6, 4.0)  # far up in the +-2 pi range: the answers' turns nearest it lie above 0 mostly
    s = ur5.ik_all(T, q0=q0)
    every = ur5.ik_all(T, turns=True)
    best = np.abs(every.q - q0).max(1).min()
    assert abs(s.distance[0] - best) < 1e-9 and np.all(np.diff(s.distance) >= 0)


@pytest.mark.slow
def test_ur5_wrist_singular_target_says_so(ur5):
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.7])  # q5 = 0: axes 4 and 6 aligned, a continuum
    T = ur5_fk(q)
    s = ur5.ik_all(T)
    assert s.singular and not s.complete and len(s) >= 1
    for a in s.q:
        assert pose_error(ur5_fk(a), T) < 1e-9


@pytest.mark.slow
def test_ik_all_from_threads_equals_a_serial_run(ur5):
    rng = np.random.default_rng(10)
    targets = [ur5_fk(ur5.random_q(rng)) for _ in range(20)]
    serial = [ur5.ik_all(T, q0=np.zeros(6)).q for T in targets]
    out = {}

    def work(k):
        out[k] = [ur5.ik_all(T, q0=np.zeros(6)).q for T in targets]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(4):
        assert all(np.array_equal(a, b) for a, b in zip(out[k], serial))


# -- 7-DOF: a locked (free) joint, and the empty-set guarantee ---------------------------------------

@pytest.fixture(scope="module")
def panda():
    from generated import panda as module

    return module.robot


@pytest.mark.slow
def test_panda_with_a_locked_joint_keeps_it_and_meets_the_target(panda):
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = panda.random_q(rng)
        T = panda_fk(q)
        s = panda.ik_all(T, free={"panda_joint7": float(q[6])}, attempts=32)
        # the locked chain has a closed form (tests/runtime/test_free_joint.py): every answer
        assert len(s) >= 1 and s.method.startswith("free_joint:panda_joint7:closed_form:")
        assert s.complete or s.singular
        for a in s.q:
            assert a[6] == q[6] and panda.within_limits(a) and pose_error(panda_fk(a), T) < 1e-10
    swept = panda.ik_all(T, free={"panda_joint7": None}, free_samples=3, attempts=16)
    values = np.linspace(panda.lower[6], panda.upper[6], 3)
    for a in swept.q:
        assert np.any(a[6] == values) and pose_error(panda_fk(a), T) < 1e-10


@pytest.mark.slow
def test_a_target_ik_solves_never_yields_an_empty_set(panda):
    """One random start each (attempts=1) often misses on the Panda; ik's own solve is the
    fallback, so whenever ik converges, ik_all has an answer."""
    rng = np.random.default_rng(12)
    fallbacks = 0
    for _ in range(200):
        T = panda_fk(panda.random_q(rng))
        single = panda.ik(T)
        s = panda.ik_all(T, attempts=1)
        if single.converged:
            assert len(s) >= 1
        fallbacks += s.candidates == 2
        for a in s.q:
            assert pose_error(panda_fk(a), T) < 1e-9
    assert fallbacks > 0  # the fallback was exercised


@pytest.mark.slow  # compiles two robots' solvers
@pytest.mark.parametrize("name", ["ur5_urdf", "puma560"])  # the Stanford arm's prismatic joint: hardly any
def test_a_root_flagged_out_of_reach_adds_no_answer(name):
    """ik_all skips a closed-form root flagged -1.0 (the least squares of a branch out of reach)
    instead of polishing it. Justified where it is: away from the wrist singularity, the loop
    started from every such root (within the limits) either fails or lands on an exact root's
    answer, never on another one (targets of random configurations, and some moved out toward or
    past the edge of the reach)."""
    import importlib

    from ikgen.runtime.all_solutions_core import _into_limits

    module = importlib.import_module(f"generated.{name}")
    robot = module.robot
    rng = np.random.default_rng(11)
    prismatic = ~np.array(module.REVOLUTE)
    q_raw, flags = np.zeros((8, 6)), np.zeros(8)
    flagged = 0
    for k in range(300):
        q_true = robot.random_q(rng)
        if abs(math.sin(q_true[4])) < 1e-3:
            continue
        target = robot.fk(q_true)
        if k % 2:  # some targets near or past the edge of the reach, where branches leave it
            target[:3, 3] *= rng.uniform(0.9, 1.3)
        count = module.closed_form_all(module.CLOSED_FORM_GEOMETRY, target, q_raw, flags)
        exact = [q for q, f in zip(q_raw[:count], flags[:count]) if f == 1.0]
        for q, f in zip(q_raw[:count], flags[:count]):
            start = np.array([_into_limits(q[i], robot.lower[i], robot.upper[i], False, not prismatic[i])
                              for i in range(6)])
            if f != -1.0 or np.isnan(start).any():
                continue
            flagged += 1
            result = robot.ik(target, q0=start, closed_form=False, start_table=False, max_restarts=0, max_iter=100)
            if result.converged:
                assert min(np.abs(np.where(prismatic, result.q - e, _wrapped(result.q - e))).max()
                           for e in exact) < 1e-6
    assert flagged > 20  # the property was tested on many such roots
