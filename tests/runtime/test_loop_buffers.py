"""The loop's preallocated buffers and small solves: what the speed work (no allocation per
solve, a reused work space, the L D L^T solve, the final descent) must not break."""
from __future__ import annotations

import numba
import numpy as np
import pytest

from ikgen.runtime.linalg import ldl_solve


@numba.njit
def _ldl(M, b, n):
    x = np.empty(n)
    dinv = np.empty(n)
    ok = ldl_solve(M, b, x, dinv, n)
    return ok, x


@pytest.mark.parametrize("n", [1, 2, 6, 7, 12])
def test_ldl_solve_matches_numpy_on_random_spd_systems(n):
    rng = np.random.default_rng(n)
    for _ in range(20):
        J = rng.normal(size=(6, n))
        A = J.T @ J + rng.uniform(1e-6, 1.0) * np.eye(n)
        b = rng.normal(size=n)
        ok, x = _ldl(A.copy(), b.copy(), n)
        assert ok
        assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-9, atol=1e-12)


def test_ldl_solve_reports_a_matrix_that_is_not_positive_definite():
    ok, _ = _ldl(np.array([[1.0, 2.0], [2.0, 1.0]]), np.ones(2), 2)
    assert not ok
    ok, _ = _ldl(np.zeros((3, 3)), np.ones(3), 3)
    assert not ok


def test_reused_work_space_gives_the_same_answers_as_a_fresh_one(ur5, rng):
    """robot.ik reuses one work space: a solve must not depend on what the last one left in it."""
    problems = [(ur5.fk(ur5.random_q(rng)), ur5.random_q(rng)) for _ in range(20)]
    warm = [ur5.ik(T, q0) for T, q0 in problems]  # one after another, in the shared buffer
    for (T, q0), a in zip(problems, warm):
        ur5._ws[:] = np.nan  # poison it: anything read before it is written would show
        b = ur5.ik(T, q0)
        assert np.array_equal(a.q, b.q) and a.iterations == b.iterations and a.status == b.status


def test_raw_entry_point_refuses_arrays_of_the_wrong_size(ur5):
    """solve_into indexes without bounds checks, so it checks every size once, up front."""
    m = ur5.module
    params, iparams = ur5.packed_options()
    T, q0, q_out = np.eye(4), np.zeros(6), np.empty(6)
    ws, hist = np.empty(m.WORKSPACE_SIZE), np.empty((0, 7))
    m.solve_into(T, q0, params, iparams, q_out, ws, hist)  # the right sizes run
    bad = [(np.eye(3), q0, params, iparams, q_out, ws, hist), (T, np.zeros(5), params, iparams, q_out, ws, hist),
           (T, q0, params[:5], iparams, q_out, ws, hist), (T, q0, params, iparams[:4], q_out, ws, hist),
           (T, q0, params, iparams, np.empty(3), ws, hist), (T, q0, params, iparams, q_out, ws[:-1], hist),
           (T, q0, params, iparams, q_out, ws, np.empty((5, 3)))]
    for args in bad:
        with pytest.raises(ValueError, match="wrong size"):
            m.solve_into(*args)


def test_unreachable_position_ends_at_a_local_minimum_of_the_distance(ur5):
    """Out of reach (2 m away; the UR5 reaches under 1 m): the answer is where the distance stops
    falling, not wherever the last restart was cut off, so no small joint move brings the tool
    closer. (A position target: its Jacobian is exact, so its minimum is a true one.)"""
    p = np.array([2.0, 0.3, 0.4])
    r = ur5.ik(p, q0=np.full(6, 0.3), max_restarts=3, max_iter=400)
    assert not r.converged and r.iterations <= 400

    def distance(q):
        return np.linalg.norm(ur5.fk(q)[:3, 3] - p)

    assert r.position_error == pytest.approx(distance(r.q), rel=1e-9)
    rng = np.random.default_rng(0)
    for _ in range(300):
        assert distance(r.q + rng.normal(scale=1e-3, size=6)) > distance(r.q) - 1e-9
