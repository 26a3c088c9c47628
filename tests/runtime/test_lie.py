"""The rotation logarithm and the pose residual, against independent constructions."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ikgen.runtime.lie import matrix_to_quat, quat_to_matrix, rotation_error, rotation_log_np


def rodrigues(axis, angle):
    """exp([axis * angle]) written out independently (unit axis)."""
    x, y, z = axis
    K = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


axes = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1).map(unit)


@settings(max_examples=200, deadline=None)
@given(axis=axes, angle=st.floats(0.0, math.pi - 1e-6))
def test_log_recovers_axis_times_angle(axis, angle):
    w = rotation_log_np(rodrigues(axis, angle))
    assert np.allclose(w, axis * angle, atol=1e-12)


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-9, 1e-6, 1e-3])
def test_log_is_accurate_for_tiny_angles(angle, rng):
    axis = unit(rng.normal(size=3))
    w = rotation_log_np(rodrigues(axis, angle))
    assert np.allclose(w, axis * angle, rtol=1e-9, atol=1e-300)


@pytest.mark.parametrize("gap", [1e-3, 1e-6, 1e-9, 1e-12, 0.0])
def test_log_is_accurate_near_pi(gap, rng):
    axis = unit(rng.normal(size=3))
    angle = math.pi - gap
    w = rotation_log_np(rodrigues(axis, angle))
    assert abs(np.linalg.norm(w) - angle) < 1e-12
    # the axis is determined (up to sign at exactly pi, where both signs are the same rotation)
    assert min(np.linalg.norm(w - axis * angle), np.linalg.norm(w + axis * angle)) < 1e-7
    assert np.allclose(rodrigues(unit(w), np.linalg.norm(w)), rodrigues(axis, angle), atol=1e-12)
    if gap >= 1e-6:
        assert np.allclose(w, axis * angle, atol=1e-7)  # away from pi exactly, the sign is right too


def test_rotation_error_is_the_angle_between_rotations(rng):
    for _ in range(50):
        R = rodrigues(unit(rng.normal(size=3)), rng.uniform(0, math.pi))
        angle = rng.uniform(0, math.pi)
        assert math.isclose(rotation_error(R, R @ rodrigues(unit(rng.normal(size=3)), angle)), angle, abs_tol=1e-9)


def test_quaternion_round_trip_and_sign(rng):
    for _ in range(50):
        R = rodrigues(unit(rng.normal(size=3)), rng.uniform(0, math.pi))
        q = matrix_to_quat(R)
        assert q[3] >= 0 and math.isclose(np.linalg.norm(q), 1.0)
        assert np.allclose(quat_to_matrix(*q), R, atol=1e-12)
        assert np.allclose(quat_to_matrix(*(-q)), R, atol=1e-12)


def test_pose_residual_linearises_with_the_geometric_jacobian(ur5, rng):
    """e(q + dq) ~= e(q) - J dq near the target, for the base-frame error twist the loop minimises
    (far from it the rotation part is first order only: the loop's model, like Newton's)."""
    from generated import ur5 as module
    from ikgen.runtime.lie import pose_residual

    q_target = ur5.random_q(rng)
    target = ur5.fk(q_target)
    q = q_target + 1e-5 * rng.normal(size=6)
    dq = 1e-6 * rng.normal(size=6)
    F, J = np.empty((4, 4)), np.empty((6, 6))
    e0, e1, w, work = np.empty(6), np.empty(6), np.ones(6), np.empty((3, 3))
    module.fk_jacobian(q, F, J)
    pose_residual(F, target, 0, J, e0, w, work)
    J0 = J.copy()
    module.fk_jacobian(q + dq, F, J)
    pose_residual(F, target, 0, J, e1, w, work)
    assert np.allclose(e1, e0 - J0 @ dq, atol=1e-10)
