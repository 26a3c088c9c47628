"""The lecture's planar 2R arm (L1 = L2 = 1): closed form and Newton-Raphson, as on the slides."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tests.helpers import run_cli

PI = math.pi


def closed_form(x, y, L1=1.0, L2=1.0):
    """Both elbow solutions from the lecture's eq. (16)."""
    c2 = (x * x + y * y - L1 * L1 - L2 * L2) / (2 * L1 * L2)
    out = []
    for sign in (+1, -1):
        s2 = sign * math.sqrt(1 - c2 * c2)
        th2 = math.atan2(s2, c2)
        th1 = math.atan2(y, x) - math.atan2(L2 * s2, L1 + L2 * c2)
        out.append((th1, th2))
    return out


def fk_by_hand(q):
    return np.array([math.cos(q[0]) + math.cos(q[0] + q[1]), math.sin(q[0]) + math.sin(q[0] + q[1])])


def same_angles(a, b, tol):
    d = (np.asarray(a) - np.asarray(b) + PI) % (2 * PI) - PI
    return bool(np.all(np.abs(d) < tol))


def test_closed_form_gives_the_lectures_two_elbow_solutions():
    (a1, a2), (b1, b2) = closed_form(1.0, 1.0)
    assert math.isclose((1 * 1 + 1 * 1 - 1 - 1) / 2, 0.0)  # C2 = 0 on the slide
    assert math.isclose(a2, PI / 2) and math.isclose(b2, -PI / 2)
    assert math.isclose(a1, PI / 4 - PI / 4, abs_tol=1e-15) and math.isclose(b1, PI / 4 + PI / 4)
    for q in closed_form(1.0, 1.0):
        assert np.allclose(fk_by_hand(q), [1, 1], atol=1e-14)


def test_generated_fk_matches_the_board_equations(planar2r, rng):
    for _ in range(20):
        q = rng.uniform(-PI, PI, 2)
        assert np.allclose(planar2r.fk(q), fk_by_hand(q), atol=1e-14)


@pytest.mark.parametrize("guess", [(PI / 3, PI / 3), (PI / 3, -PI / 3)])
def test_newton_from_the_lectures_guesses_converges_in_a_few_iterations(planar2r, guess):
    result = planar2r.ik([1.0, 1.0], q0=guess, method="newton", tol=1e-5)
    assert result.converged and result.status == "converged"
    assert result.iterations <= 6
    assert np.all(np.abs(fk_by_hand(result.q) - [1, 1]) < 1e-5)  # the lecture's test, by an independent FK
    assert any(same_angles(result.q, sol, 1e-4) for sol in closed_form(1.0, 1.0))


def test_guess_near_the_singular_configuration_needs_noticeably_more_iterations(planar2r):
    fast = planar2r.ik([1.0, 1.0], q0=(PI / 3, PI / 3), method="newton", tol=1e-5)
    slow = planar2r.ik([1.0, 1.0], q0=(PI / 3, 0.2), method="newton", tol=1e-5)
    assert slow.converged
    assert slow.iterations >= 2 * fast.iterations
    assert any(same_angles(slow.q, sol, 1e-4) for sol in closed_form(1.0, 1.0))


def test_singular_start_neither_crashes_nor_returns_nan(planar2r):
    result = planar2r.ik([1.0, 1.0], q0=(PI / 3, 0.0), method="newton", tol=1e-5)
    assert result.status == "singular" and not result.converged
    assert np.all(np.isfinite(result.q)) and math.isfinite(result.error)
    # damped least squares copes with the same start
    dls = planar2r.ik([1.0, 1.0], q0=(PI / 3, 0.0), method="dls")
    assert dls.converged and np.all(np.abs(fk_by_hand(dls.q) - [1, 1]) < 1e-10)


def test_new_target_from_the_opposite_start_converges(planar2r):
    result = planar2r.ik([0.5, 0.2], q0=(0.0, -PI / 2), method="newton", tol=1e-5)
    assert result.converged
    assert np.all(np.abs(fk_by_hand(result.q) - [0.5, 0.2]) < 1e-5)


def test_newton_history_is_the_sequence_of_lecture_iterates(planar2r):
    result = planar2r.ik([1.0, 1.0], q0=(PI / 3, PI / 3), method="newton", tol=1e-5, history=True)
    hist = result.history
    assert hist.shape == (result.iterations + 1, 2)
    assert np.allclose(hist[0], [PI / 3, PI / 3])
    # each step is q <- q + J^-1 (mu_a - mu_e), recomputed here with the board's Jacobian
    for k in range(len(hist) - 1):
        t1, t2 = hist[k]
        J = np.array([[-math.sin(t1 + t2) - math.sin(t1), -math.sin(t1 + t2)],
                      [math.cos(t1 + t2) + math.cos(t1), math.cos(t1 + t2)]])
        step = np.linalg.solve(J, np.array([1.0, 1.0]) - fk_by_hand(hist[k]))
        expected = (hist[k] + step + PI) % (2 * PI) - PI
        assert same_angles(hist[k + 1], expected, 1e-9)
    errors = result.history_error
    assert errors[-1] < 1e-5 <= errors[-2]
    # quadratic convergence: the last error is far below the square-ish of the one before
    assert errors[-1] < 10 * errors[-2] ** 2


@pytest.mark.slow  # a fresh process compiles the arm from its robot file (the cache route)
def test_cli_solves_the_lecture_example_as_json(planar2r):
    """The CLI takes the lecture's guess as written on the slide (pi/3) and gives the Python
    API's answer from q0 = (pi/3, pi/3), bit for bit."""
    proc = run_cli("solve", "robots/planar2r.yaml", "--target", "1", "1", "--guess", "pi/3", "pi/3",
                   "--method", "newton", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert {"q", "converged", "iterations", "error", "status"} <= set(data)
    assert data["converged"] is True and data["status"] == "converged"
    assert np.all(np.abs(fk_by_hand(data["q"]) - [1, 1]) < 1e-10)
    assert any(same_angles(data["q"], sol, 1e-8) for sol in closed_form(1.0, 1.0))
    assert data["q"] == planar2r.ik([1.0, 1.0], q0=(PI / 3, PI / 3), method="newton").q.tolist()
