"""Build pose targets from the forms users have.

Quaternions: ``quat_xyzw`` is the ROS / scipy / Eigen-coeffs order (x, y, z, w);
``quat_wxyz`` the order of roboticstoolbox, pinocchio's constructor, MuJoCo and transforms3d
(w, x, y, z). Both must be unit length (within 1e-6; they are then normalised exactly);
q and -q are the same rotation. Roll-pitch-yaw is the URDF/ROS fixed-axis convention
R = Rz(yaw) Ry(pitch) Rx(roll).
"""
from __future__ import annotations

import numpy as np

from ikgen.errors import SolverInputError
from ikgen.runtime.inputs import describe, not_real
from ikgen.runtime.rotations import quat_to_matrix, rpy_to_matrix


def _vec(values, n, what):
    if not_real(values):
        raise SolverInputError(f"{what}: expected {n} real numbers, found {describe(values)}")
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise SolverInputError(f"{what}: expected {n} numbers, found {describe(values)}") from None
    if arr.shape != (n,):
        raise SolverInputError(f"{what}: expected {n} numbers, found shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise SolverInputError(f"{what}: every entry must be finite, found {arr.tolist()}")
    return arr


def pose(position, quat_xyzw=None, quat_wxyz=None, rpy=None, matrix=None) -> np.ndarray:
    """A (4, 4) T_base_tool from a position (3,) and at most one orientation form."""
    given = [x is not None for x in (quat_xyzw, quat_wxyz, rpy, matrix)]
    if sum(given) > 1:
        raise SolverInputError("give at most one orientation: quat_xyzw, quat_wxyz, rpy or matrix")
    T = np.eye(4)
    T[:3, 3] = _vec(position, 3, "position")
    if quat_xyzw is not None or quat_wxyz is not None:
        name = "quat_xyzw" if quat_xyzw is not None else "quat_wxyz"
        qv = _vec(quat_xyzw if quat_xyzw is not None else quat_wxyz, 4, name)
        if quat_wxyz is not None:
            qv = qv[[1, 2, 3, 0]]
        norm = float(np.linalg.norm(qv))
        if abs(norm - 1.0) > 1e-6:
            raise SolverInputError(f"{name}: quaternion has norm {norm:.9g}; expected a unit quaternion "
                                   "(divide it by its norm)")
        T[:3, :3] = quat_to_matrix(*(qv / norm))
    elif rpy is not None:
        T[:3, :3] = rpy_to_matrix(*_vec(rpy, 3, "rpy"))
    elif matrix is not None:
        if not_real(matrix):
            raise SolverInputError(f"matrix: expected a (3, 3) rotation of real numbers, found {describe(matrix)}")
        try:
            R = np.asarray(matrix, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise SolverInputError(f"matrix: expected a (3, 3) rotation of numbers, found {describe(matrix)}") from None
        if R.shape != (3, 3) or not np.all(np.isfinite(R)):
            raise SolverInputError(f"matrix: expected a finite (3, 3) rotation, found shape {R.shape}")
        deviation = float(np.abs(R.T @ R - np.eye(3)).max())
        if deviation > 1e-6 or np.linalg.det(R) < 0:
            raise SolverInputError(f"matrix: not a rotation (R^T R - I is {deviation:.3g} off, det {np.linalg.det(R):.6g}); "
                                   "expected an orthonormal matrix with det +1")
        T[:3, :3] = R
    return T
