"""robot.all_solver (ik_all with its settings bound) and ik_all's one-call path (all_at), judged
against ik_all's checked Python path, an independent numpy DH product, a dense search by ik
from many starts, and a serial run for threads."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from ikgen.errors import SolverInputError
from ikgen.runtime import all_solutions, all_solutions_core
from tests.runtime.ik_all_reference import pose_error, ur5_fk

TWO_PI = 2 * math.pi
# the Puma 560's standard DH table (a, alpha, d), as in robots/puma560.yaml: the independent FK
PUMA_DH = ((0.0, math.pi / 2, 0.0), (0.4318, 0.0, 0.0), (0.0203, -math.pi / 2, 0.15005),
           (0.0, math.pi / 2, 0.4318), (0.0, -math.pi / 2, 0.0), (0.0, 0.0, 0.0))


def puma_fk(q) -> np.ndarray:
    T = np.eye(4)
    for (a, alpha, d), t in zip(PUMA_DH, q):
        ct, st, ca, sa = math.cos(t), math.sin(t), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d],
                          [0, 0, 0, 1.0]])
    return T


def _checked(robot, target, **kw):
    """ik_all by its checked Python path (the arrays packed in Python, all_into)."""
    return all_solutions.checked_ik_all(robot, target, **kw)


def _same(a, b):
    """The same answers, per-answer fields, flags, branch signs and IKResult objects (a packed
    result of the one-call path makes each from its one array)."""
    same_branches = (a.branches is None and b.branches is None) or np.array_equal(a.branches, b.branches)
    return (np.array_equal(a.q, b.q) and np.array_equal(a._meta, b._meta) and a.complete == b.complete
            and a.singular == b.singular and a.method == b.method and a.candidates == b.candidates
            and same_branches and len(a) == len(b) and [r._info for r in a] == [r._info for r in b]
            and all(np.array_equal(r.q, s.q) for r, s in zip(a, b)))


# -- the lecture's arm (sampled starts through all_at; the fast subset) ---------------------------

def test_solver_and_into_equal_ik_all(planar2r):
    solver = planar2r.all_solver(metric="l2")
    out = np.empty((4, 2))
    for target, q0 in (([1.0, 1.0], None), (np.array([1.2, 0.4]), np.array([0.3, -0.2])), ([3.0, 0.0], None)):
        expected = planar2r.ik_all(target, q0=q0, metric="l2")
        assert _same(solver(target, q0), expected)
        assert _same(expected, _checked(planar2r, target, q0=q0, metric="l2"))
        k = solver.into(target, q0, out)
        assert k == len(expected) and np.array_equal(out[:k], expected.q)


def test_into_a_smaller_array_writes_the_nearest_and_returns_the_count(planar2r):
    solver = planar2r.all_solver()
    q0 = np.array([0.1, 1.4])
    every = solver([1.0, 1.0], q0)
    out = np.full((1, 2), np.nan)
    assert solver.into(np.array([1.0, 1.0]), q0, out) == len(every) == 2
    assert np.array_equal(out[0], every.q[0])


@pytest.mark.parametrize("call, message", [
    (lambda r: r.all_solver(metric="manhattan"), "^metric: expected 'max', 'l2' or 2 per-joint weights"),
    (lambda r: r.all_solver(turns="yes"), "^turns: expected True or False"),
    (lambda r: r.all_solver(attempts=0), "^attempts"),
    (lambda r: r.all_solver(accept=3), "^accept: expected a callable"),
    (lambda r: r.all_solver(damping=0.5), "^damping"),
    (lambda r: r.all_solver()(np.array([np.nan, 1.0])), "^target"),
    (lambda r: r.all_solver()(np.array([1.0, 1.0]), np.array([0.0, np.nan])), "^q0: every entry must be finite"),
    (lambda r: r.all_solver().into([1.0, 1.0], None, np.empty((4, 3))),
     r"^q_out: expected a writeable C-contiguous float64 array of shape \(k_max, 2\)"),
    (lambda r: r.all_solver().into([1.0, 1.0], None, np.empty((4, 2), dtype=np.float32)), "^q_out: expected"),
])
def test_bad_input_is_one_line(planar2r, call, message):
    with pytest.raises(SolverInputError, match=message) as info:
        call(planar2r)
    assert "\n" not in str(info.value)


def test_ik_all_refuses_bad_input_on_its_one_call_path_as_before(planar2r):
    """A C-contiguous float64 target and q0 take all_at; what it cannot accept falls back to the
    checked path, which says what is wrong."""
    with pytest.raises(SolverInputError, match="^q0: every entry must be finite"):
        planar2r.ik_all(np.array([1.0, 1.0]), q0=np.array([math.nan, 0.0]))
    with pytest.raises(SolverInputError, match="^target"):
        planar2r.ik_all(np.array([math.inf, 1.0]))


def test_clearly_regular_never_contradicts_the_full_pivoting_test():
    """The cheap determinant bound only ever says "regular" where full pivoting agrees; singular
    and nearly singular matrices are left to the full test."""
    rng = np.random.default_rng(3)
    work = np.empty(36)
    settled = 0
    for k in range(3000):
        A = rng.normal(size=(6, 6)) * rng.uniform(0.01, 2.0, size=6)  # rows of different scales
        if k % 3 == 0:  # nearly rank-deficient: one row a mix of the others
            A[5] = A[:5].T @ rng.normal(size=5) + rng.normal(size=6) * 10.0 ** rng.uniform(-9, -3)
        big = float(np.abs(A).max())
        work[:] = A.ravel()
        if all_solutions_core._clearly_regular(work, 6, big, float((A * A).sum())):
            settled += 1
            assert not all_solutions_core._singular(A, np.eye(4), 6, 6, work, -np.ones(6), np.ones(6), np.zeros(6))
            assert np.linalg.svd(A, compute_uv=False)[-1] >= 6e-6 * big  # sigma_min >= n * threshold
    assert settled > 1000  # it settles the common case


def test_a_locked_joints_column_is_left_out_of_the_singularity_test():
    """A 7-joint arm with one joint locked (lower == upper) is the square problem of the other six."""
    rng = np.random.default_rng(4)
    work = np.empty(49)
    lower, upper = -np.ones(7), np.ones(7)
    lower[2] = upper[2] = 0.3
    for k in range(200):
        A = rng.normal(size=(6, 6))
        if k % 2:
            A[:, 5] = A[:, :5] @ rng.normal(size=5)  # rank 5
        J = np.insert(A, 2, rng.normal(size=6), axis=1)  # the locked joint's column: any values
        assert all_solutions_core._singular(J, np.eye(4), 6, 7, work, lower, upper, np.zeros(6)) == bool(k % 2)
        assert not all_solutions_core._singular(J, np.eye(4), 6, 7, work, -np.ones(7), np.ones(7), np.zeros(6))  # redundant: never


def test_threads_get_the_serial_answers(planar2r):
    solver = planar2r.all_solver()
    rng = np.random.default_rng(4)
    targets = [np.array([math.cos(a) + math.cos(a + b), math.sin(a) + math.sin(a + b)])
               for a, b in rng.uniform(-2.5, 2.5, size=(30, 2))]
    serial = [solver(T).q for T in targets]
    results, errors = {}, []

    def work(k):
        try:
            out = np.empty((4, 2))
            got = []
            for T in targets:
                n = solver.into(T, None, out)
                got.append(out[:n].copy())
                assert np.array_equal(planar2r.ik_all(T).q, got[-1])
            results[k] = got
        except Exception as exc:  # reported by the main thread
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for k in range(8):
        assert all(np.array_equal(a, b) for a, b in zip(results[k], serial))


# -- the closed-form arms ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def puma():
    from generated import puma560 as module

    return module.robot


@pytest.mark.slow
def test_ur5_one_call_path_equals_the_checked_path(ur5):
    """Same answers, order, errors, flags and candidates as ik_all's checked Python path; every
    answer meets the target by an independent DH product."""
    rng = np.random.default_rng(11)
    solver = ur5.all_solver()
    solver_q0 = ur5.all_solver(metric="l2", turns=True)
    out = np.empty((8, 6))
    for k in range(60):
        q = ur5.random_q(rng)
        if k % 6 == 0:
            q[4] = 0.0  # wrist-singular targets too
        T = ur5_fk(q)
        expected = _checked(ur5, T)
        assert _same(ur5.ik_all(T), expected) and _same(solver(T), expected)
        n = solver.into(T, None, out)
        assert n == len(expected) and np.array_equal(out[:n], expected.q)
        q0 = ur5.random_q(rng)
        assert _same(solver_q0(T, q0), _checked(ur5, T, q0=q0, metric="l2", turns=True))
        for a in expected.q:
            assert pose_error(ur5_fk(a), T) < 1e-10
        if k % 6:
            assert expected.complete and np.all(expected.iterations == 0)  # each confirmed by its first FK
    with pytest.raises(SolverInputError, match="^q0: elbow = 7 is outside its limits"):
        solver(T, np.array([0.0, 0.0, 7.0, 0.0, 0.0, 0.0]))
    with pytest.raises(SolverInputError, match="^target"):
        solver(np.full((4, 4), np.nan))


@pytest.mark.slow
def test_puma_set_is_every_answer_a_dense_search_finds(puma):
    """Every answer meets the target by an independent DH product, and ik from 150 random starts
    finds no configuration outside the set (modulo turns)."""
    rng = np.random.default_rng(12)
    solver = puma.all_solver()
    for _ in range(8):
        T = puma_fk(puma.random_q(rng))
        s = solver(T)
        assert _same(s, _checked(puma, T)) and s.complete
        for a in s.q:
            assert pose_error(puma_fk(a), T) < 1e-10 and puma.within_limits(a)
        for _ in range(150):
            r = puma.ik(T, puma.random_q(rng))
            if r.converged:
                d = np.abs((s.q - r.q + math.pi) % TWO_PI - math.pi).max(1)
                assert d.min() < 1e-6, r.q


@pytest.mark.slow
def test_puma_solver_from_eight_threads(puma):
    solver = puma.all_solver(metric="l2")
    rng = np.random.default_rng(13)
    targets = [puma_fk(puma.random_q(rng)) for _ in range(40)]
    q0 = puma.default_q0.copy()
    serial = [solver(T, q0).q for T in targets]
    results, errors = {}, []

    def work(k):
        try:
            results[k] = [solver(T, q0).q for T in targets]
        except Exception as exc:
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert all(all(np.array_equal(a, b) for a, b in zip(results[k], serial)) for k in range(8))


@pytest.mark.slow
def test_position_only_target_takes_the_checked_path(ur5):
    T = ur5_fk(np.array([0.3, -1.0, 1.2, 0.4, 0.7, 0.2]))
    solver = ur5.all_solver()
    s = solver(T[:3, 3])
    assert _same(s, _checked(ur5, T[:3, 3])) and s.method == "sampling"


@pytest.mark.slow
def test_the_raw_answers_carry_their_own_cosines_and_sines(ur5, puma):
    """After a call, each raw closed-form answer's row holds its angles and, from the family, their
    cosines and sines (what the confirmation's FK reads): equal to cos and sin of the angles; the
    answers are confirmed by that first FK (0 iterations) and meet the target by an independent DH
    product."""
    rng = np.random.default_rng(8)
    for robot, fk in ((ur5, ur5_fk), (puma, puma_fk)):
        solver = robot.all_solver()
        for _ in range(40):
            T = fk(robot.random_q(rng))
            found = solver(T)
            raw = robot._all_buffers[-1].raw_q
            n = robot.dof
            rows = raw[:found.candidates]
            assert rows.shape[1] == 3 * n and not np.isnan(rows[:, n]).any()
            assert np.allclose(np.cos(rows[:, :n]), rows[:, n:2 * n], rtol=0, atol=1e-12)
            assert np.allclose(np.sin(rows[:, :n]), rows[:, 2 * n:], rtol=0, atol=1e-12)
            assert np.all(found.iterations == 0) and all(pose_error(fk(a), T) < 1e-10 for a in found.q)
