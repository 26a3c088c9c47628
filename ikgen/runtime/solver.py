"""The Python facade over a generated module: validation, defaults, one jitted call, a result.

Not converging is a result (``IKResult.converged`` is False, with the closest q found and
its error), never an exception; bad requests raise :class:`~ikgen.errors.SolverInputError`.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from ikgen.errors import SolverInputError, did_you_mean
from ikgen.runtime import loop as _loop

METHODS = {"newton": _loop.NEWTON, "dls": _loop.DLS}
FRAMES = {"base": 0, "tool": 1}
MAX_ITER = 10_000_000        # iteration budgets beyond this are a typo (and overflow int64 if huge)
MAX_HISTORY_ROWS = 1_000_000  # history=True allocates max_iter + max_restarts + 1 rows up front


@dataclass
class IKResult:
    """One IK answer.

    q: (n,) joint values (rad or m). converged: the final FK matches the target within tol
    (every |error component| < tol for vector tasks; position and rotation error norms < tol for
    pose tasks) and q is within the joint limits. error: that measure at q (m or rad);
    position_error / orientation_error: its parts for pose tasks. status: one of
    converged, max_iter, singular, stalled, out_of_limits, nonfinite. history: (k, n) iterates
    and history_error: (k,) their errors, when requested."""

    q: np.ndarray
    converged: bool
    status: str
    iterations: int
    restarts: int
    error: float
    position_error: float
    orientation_error: float
    history: np.ndarray | None = field(default=None, repr=False)
    history_error: np.ndarray | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        out = {"q": [float(v) for v in self.q], "converged": bool(self.converged), "status": self.status,
               "iterations": int(self.iterations), "restarts": int(self.restarts), "error": float(self.error),
               "position_error": float(self.position_error), "orientation_error": float(self.orientation_error)}
        if self.history is not None:
            out["history"] = self.history.tolist()
            out["history_error"] = self.history_error.tolist()
        return out


def _complex(value) -> bool:
    """True for complex input (np.asarray(..., float64) would silently drop the imaginary part)."""
    try:
        return bool(np.iscomplexobj(value))
    except (TypeError, ValueError):  # ragged lists: the float conversion reports them
        return False


def _as_float_array(value, what):
    if isinstance(value, (str, bytes, dict)) or _complex(value):
        raise SolverInputError(f"{what}: expected real numbers, found {_short(value)}")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise SolverInputError(f"{what}: expected numbers, found {_short(value)}") from None
    if not np.all(np.isfinite(arr)):
        raise SolverInputError(f"{what}: every entry must be finite, found {_short(arr.tolist())}")
    return arr


def _short(value, limit=80):
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _is_real(value):
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _is_int(value):
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


class Robot:
    """A robot backed by a generated module (``ikgen.load`` or ``generated.<name>.robot``).

    Attributes: name, dof, joint_names, lower/upper (n,) limits, continuous (n,) bool,
    task ("vector", "pose" or "position"), task_names, task_dim, module."""

    def __init__(self, module):
        self.module = module
        self.name = module.NAME
        self.dof = module.DOF
        self.joint_names = tuple(module.JOINT_NAMES)
        self.lower = np.array(module.Q_LOWER, dtype=np.float64)
        self.upper = np.array(module.Q_UPPER, dtype=np.float64)
        self.continuous = np.array(module.CONTINUOUS, dtype=np.bool_)
        self.task = module.TASK
        self.task_names = tuple(module.TASK_NAMES)
        self.task_dim = module.TASK_DIM
        self.source = module.SOURCE
        self._fk_shape = (4, 4) if self.task == "pose" else (self.task_dim,)

    def __repr__(self):
        return f"<ikgen.Robot {self.name!r}: {self.dof} joints, task {self.task} {self.task_names}>"

    # -- kinematics ------------------------------------------------------------------------------
    def _q(self, q, what="q"):
        arr = _as_float_array(q, what)
        if arr.shape != (self.dof,):
            raise SolverInputError(f"{what}: expected {self.dof} joint values {self.joint_names}, "
                                   f"found shape {arr.shape}")
        return np.ascontiguousarray(arr)

    def fk(self, q) -> np.ndarray:
        """Task value at q: T_base_tool (4, 4) for pose robots, mu (m,) otherwise."""
        out = np.empty(self._fk_shape)
        self.module.fk(self._q(q), out)
        return out

    def jacobian(self, q) -> np.ndarray:
        """(m, n) Jacobian: d(mu)/dq, or the geometric Jacobian in the base frame [v; omega]."""
        out = np.empty((self.task_dim, self.dof))
        self.module.jacobian(self._q(q), out)
        return out

    def points(self, q) -> np.ndarray:
        """(k, d) positions of the drawable points (joint origins, tool) at q."""
        out = np.empty(self.module.POINTS_SHAPE)
        self.module.points(self._q(q), out)
        return out

    def within_limits(self, q) -> bool:
        q = np.asarray(q, dtype=float)
        return bool(np.all(self.continuous | ((q >= self.lower) & (q <= self.upper))))

    def random_q(self, rng) -> np.ndarray:
        """A configuration drawn uniformly within the limits (continuous joints in [-pi, pi))."""
        return rng.uniform(self.lower, self.upper)

    # -- inverse kinematics ------------------------------------------------------------------------
    def _target(self, target, weights):
        arr = _as_float_array(target, "target")
        m = self.task_dim
        w = np.ones(m)
        if self.task == "pose":
            if arr.shape == (3,):  # position only: rotation does not count
                T = np.eye(4)
                T[:3, 3] = arr
                arr = T
                w[3:] = 0.0
            elif arr.shape != (4, 4):
                raise SolverInputError(f"target: expected a 4x4 pose T_base_tool or a position (3,), "
                                       f"found shape {arr.shape}")
            else:
                R = arr[:3, :3]
                if (np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0
                        or np.abs(arr[3] - [0, 0, 0, 1]).max() > 1e-12):
                    raise SolverInputError("target: the rotation part is not orthonormal with det +1 "
                                           "(or the last row is not [0, 0, 0, 1])")
        elif arr.shape != (m,):
            raise SolverInputError(f"target: expected {m} values {self.task_names}, found shape {arr.shape}")
        if weights is not None:
            wa = _as_float_array(weights, "weights")
            if wa.shape != (m,) or np.any(wa < 0):
                raise SolverInputError(f"weights: expected {m} non-negative values {self.task_names}, "
                                       f"found {wa.tolist()}")
            w = w * wa
        if not np.any(w > 0):
            raise SolverInputError("weights: at least one task component must have a positive weight")
        return np.ascontiguousarray(arr), w

    def _guess(self, q0):
        if q0 is None:
            mid = 0.5 * (self.lower + self.upper)
            return np.where(self.continuous, 0.0, mid)
        q = self._q(q0, "q0")
        outside = ~self.continuous & ((q < self.lower - 1e-12) | (q > self.upper + 1e-12))
        if np.any(outside):
            i = int(np.argmax(outside))
            raise SolverInputError(f"q0: {self.joint_names[i]} = {q[i]:.6g} is outside its limits "
                                   f"[{self.lower[i]:.6g}, {self.upper[i]:.6g}]")
        return np.clip(q, np.where(self.continuous, -np.inf, self.lower),
                       np.where(self.continuous, np.inf, self.upper))

    def ik(self, target, q0=None, method="dls", tol=1e-10, max_iter=None, max_restarts=None, seed=0,
           weights=None, frame="base", history=False, damping=0.1, step_max=3.0,
           attempt_iter=50) -> IKResult:
        """Solve fk(q) = target.

        target: (m,) for vector tasks; for pose robots a (4, 4) T_base_tool or a (3,) position.
        q0: (n,) start (default: mid-limits, 0 for continuous joints). method: "dls" (damped
        least squares, default) or "newton" (the lecture: q += J^-1 dmu). tol: on every
        |dmu_i| (vector) or on the position (m) and rotation (rad) error norms (pose).
        max_iter: total iterations (newton 100, dls 2000). max_restarts: random restarts within
        limits after a failed start (newton 0, dls 50), reproducible through seed. weights:
        (m,) per-component weights, 0 masks a component. frame: "base" or "tool", the frame
        of the pose error (and of the weights). history: keep every iterate."""
        if not isinstance(method, str) or method not in METHODS:
            raise SolverInputError(f"method: {_short(method)} is not one of: {', '.join(METHODS)}"
                                   + (did_you_mean(method, METHODS) if isinstance(method, str) else ""))
        if not isinstance(frame, str) or frame not in FRAMES:
            raise SolverInputError(f"frame: {_short(frame)} is not one of: {', '.join(FRAMES)}")
        for name, value in (("tol", tol), ("damping", damping), ("step_max", step_max)):
            if not (_is_real(value) and math.isfinite(value) and value > 0):
                raise SolverInputError(f"{name}: expected a positive finite number, found {_short(value)}")
        newton = method == "newton"
        max_iter = (100 if newton else 2000) if max_iter is None else max_iter
        max_restarts = (0 if newton else 50) if max_restarts is None else max_restarts
        for name, value in (("max_iter", max_iter), ("max_restarts", max_restarts), ("attempt_iter", attempt_iter)):
            if not _is_int(value) or not 0 <= value <= MAX_ITER:
                raise SolverInputError(f"{name}: expected an integer from 0 to {MAX_ITER}, found {_short(value)}")
        if not _is_int(seed) or not -2**63 <= seed < 2**63:
            raise SolverInputError(f"seed: expected an integer (64-bit), found {_short(seed)}")
        if history and max_iter + max_restarts + 1 > MAX_HISTORY_ROWS:
            raise SolverInputError(f"history: max_iter + max_restarts is {max_iter + max_restarts}; at most "
                                   f"{MAX_HISTORY_ROWS - 1} with history=True (lower max_iter)")
        target_arr, w = self._target(target, weights)
        q0_arr = self._guess(q0)
        params = np.array([tol, damping, step_max], dtype=np.float64)
        iparams = np.array([METHODS[method], max_iter, max_restarts, seed, FRAMES[frame], attempt_iter],
                           dtype=np.int64)
        q_out = np.empty(self.dof)
        info = np.empty(8)
        rows = max_iter + max_restarts + 1 if history else 0
        hist = np.empty((rows, self.dof + 1))
        self.module.solve_into(target_arr, q0_arr, w, params, iparams, q_out, info, hist)
        status = int(info[0])
        k = int(info[6])
        return IKResult(q=q_out, converged=status == _loop.CONVERGED, status=_loop.STATUS_NAMES[status],
                        iterations=int(info[1]), restarts=int(info[2]), error=float(info[3]),
                        position_error=float(info[4]), orientation_error=float(info[5]),
                        history=hist[:k, :self.dof].copy() if history else None,
                        history_error=hist[:k, self.dof].copy() if history else None)
