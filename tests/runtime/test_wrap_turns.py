"""Joints whose limits span a full turn: an iterate that passes one limit moves a turn back inside
(joint_space.project, module.WRAPS) instead of being clamped there."""
from __future__ import annotations

import math

import numpy as np
import pytest

from generated import panda_urdf, scara, ur5_urdf
from ikgen import api
from ikgen.runtime import codes, joint_space
from ikgen.symbolic.model import build_model, turn_periodic


def test_wraps_marks_the_revolute_joints_whose_limits_span_a_turn():
    assert ur5_urdf.WRAPS.tolist() == [True] * 6           # +-2 pi, and the elbow +-pi
    assert panda_urdf.WRAPS.tolist() == [False] * 7        # every Panda joint turns less than a circle
    assert scara.WRAPS.tolist() == [False, False, False, True]  # the +-360 deg roll; j3 is prismatic


@pytest.mark.parametrize("expressions, periodic", [
    ({"x": "cos(a) + cos(a + b)", "y": "sin(a) + sin(a + b)"}, [True, True]),
    ({"x": "a*sin(b)", "y": "cos(b)"}, [False, True]),     # a enters linearly
    ({"x": "cos(a/2)", "y": "sin(2*b)"}, [False, True]),   # a half angle repeats every 4 pi
])
def test_fk_expressions_wrap_only_where_sympy_proves_them_periodic(tmp_path, expressions, periodic):
    fk = "".join(f"  {name}: {text}\n" for name, text in expressions.items())
    path = tmp_path / "arm.yaml"
    path.write_text("name: arm\njoints:\n  - {name: a, type: revolute, limits: [-pi, pi]}\n"
                    "  - {name: b, type: revolute, limits: [-pi, pi]}\nfk:\n" + fk)
    assert list(turn_periodic(build_model(api.read_spec(str(path))))) == periodic


def test_project_moves_a_turning_joint_a_turn_back_and_clamps_the_rest():
    lower = np.array([-2 * math.pi, -math.pi, -1.0, -2 * math.pi])
    upper = np.array([2 * math.pi, math.pi, 1.0, 2 * math.pi])
    continuous = np.zeros(4, dtype=np.bool_)
    wraps = np.array([True, True, False, False])
    q = np.array([6.4, -3.3, 1.2, 6.4])
    joint_space.project(q, 4, lower, upper, continuous, wraps, True, True)
    assert np.allclose(q, [6.4 - 2 * math.pi, -3.3 + 2 * math.pi, 1.0, 2 * math.pi])
    q = np.array([6.4, -3.3, 1.2, 6.4])
    joint_space.project(q, 4, lower, upper, continuous, wraps, True, False)  # a local solve: clamped
    assert np.allclose(q, [2 * math.pi, -math.pi, 1.0, 2 * math.pi])


@pytest.mark.slow
def test_a_solution_a_turn_past_the_limit_is_reached_without_a_restart():
    """q0 sits just inside joint 0's upper limit 2 pi and the nearest solution is just outside it;
    clamped, the start stalls at the limit and restarts; wrapped, the first start converges a turn
    back, within the limits, to the same pose (checked with the module's FK)."""
    robot = ur5_urdf.robot
    q_outside = np.array([2 * math.pi + 0.02, -1.0, 1.2, -0.7, 1.1, 0.4])
    target = robot.fk(q_outside)
    q0 = q_outside + np.array([-0.025, 0.01, -0.01, 0.01, 0.0, -0.01])
    assert robot.within_limits(q0) and not robot.within_limits(q_outside)
    result = robot.ik(target, q0, history=True, closed_form=False)  # the numeric path under test
    assert result.converged and result.restarts == 0
    assert np.array_equal(result.history[0], q0)  # a warm start: kept, not replaced by a table row
    assert robot.within_limits(result.q) and abs(result.q[0] - 0.02) < 1e-6
    T = robot.fk(result.q)
    assert np.abs(T - target).max() < 1e-9
    # the same start as ik_path's warm pass sees it (no table, clamped): it cannot get there
    params, iparams = robot.packed_options(max_restarts=0)
    iparams = iparams.copy()
    iparams[6] = 0
    q_out = np.empty(6)
    ws = np.empty(ur5_urdf.WORKSPACE_SIZE)
    ur5_urdf.solve_into(target, q0, params, iparams, q_out, ws, np.empty((0, 7)))
    assert ws[0] != codes.CONVERGED or abs(q_out[0] - 0.02) > 1.0
