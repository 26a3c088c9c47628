"""The Python facade over a generated module: validation, defaults, one jitted call, a result.

Not converging is a result (``IKResult.converged`` is False, with the closest q found and
its error), never an exception; bad requests raise :class:`~ikgen.errors.SolverInputError`.

This module does not import numba: a robot backed by a compiled twin (``ikgen.compiled``)
starts without it. The jitted checks the facade uses come from the robot's module
(``_checks``), compiled into the twin or imported from ``ikgen.runtime.lie``.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from ikgen.errors import SolverInputError, did_you_mean
from ikgen.runtime import codes as _codes

METHODS = {"newton": _codes.NEWTON, "dls": _codes.DLS}
FRAMES = {"base": 0, "tool": 1}
MAX_ITER = 10_000_000        # iteration budgets beyond this are a typo (and overflow int64 if huge)
MAX_HISTORY_ROWS = 1_000_000  # history=True allocates max_iter + max_restarts + 1 rows up front


class IKResult:
    """One IK answer.

    q: (n,) joint values (rad or m). converged: the final FK matches the target within tol
    (every |error component| < tol for vector tasks; position and rotation error norms < tol for
    pose tasks) and q is within the joint limits. error: that measure at q (m or rad);
    position_error / orientation_error: its parts for pose tasks. status: one of
    converged, max_iter, singular, stalled, out_of_limits, nonfinite, timeout. iterations,
    restarts: what the solve took. history: (k, n) iterates and history_error: (k,) their
    errors, when requested.

    The fields other than q and the history are read from the loop's info vector when asked
    for: a control loop reads one or two of them, and building all eight took ~0.27 us of a
    ~3 us solve."""

    __slots__ = ("q", "_info", "history", "history_error")

    def __init__(self, q, converged, status, iterations, restarts, error, position_error, orientation_error,
                 history=None, history_error=None):
        if status not in _codes.STATUS_NAMES or bool(converged) != (status == "converged"):
            raise ValueError(f"IKResult: status {status!r} with converged={converged!r}")
        self.q = q
        self._info = [float(_codes.STATUS_NAMES.index(status)), iterations, restarts, error, position_error,
                      orientation_error]
        self.history = history
        self.history_error = history_error

    @property
    def converged(self) -> bool:
        return self._info[0] == _CONVERGED

    @property
    def status(self) -> str:
        return _STATUS_BY_CODE[self._info[0]]

    @property
    def iterations(self) -> int:
        return int(self._info[1])

    @property
    def restarts(self) -> int:
        return int(self._info[2])

    @property
    def error(self) -> float:
        return self._info[3]

    @property
    def position_error(self) -> float:
        return self._info[4]

    @property
    def orientation_error(self) -> float:
        return self._info[5]

    def __repr__(self):
        return (f"IKResult(q={self.q!r}, converged={self.converged}, status={self.status!r}, "
                f"iterations={self.iterations}, restarts={self.restarts}, error={self.error!r}, "
                f"position_error={self.position_error!r}, orientation_error={self.orientation_error!r})")

    def to_dict(self) -> dict:
        out = {"q": [float(v) for v in self.q], "converged": bool(self.converged), "status": self.status,
               "iterations": int(self.iterations), "restarts": int(self.restarts), "error": float(self.error),
               "position_error": float(self.position_error), "orientation_error": float(self.orientation_error)}
        if self.history is not None:
            out["history"] = self.history.tolist()
            out["history_error"] = self.history_error.tolist()
        return out


_new_object = object.__new__


def _result(q, info, history=None, history_error=None):
    """An IKResult over the loop's info vector (a list: status, iterations, restarts, errors ...)."""
    result = _new_object(IKResult)
    result.q = q
    result._info = info
    result.history = history
    result.history_error = history_error
    return result


def _complex(value) -> bool:
    """True for complex input (np.asarray(..., float64) would silently drop the imaginary part)."""
    try:
        return bool(np.iscomplexobj(value))
    except (TypeError, ValueError):  # ragged lists: the float conversion reports them
        return False


def _as_float_array(value, what, all_finite):
    if type(value) is np.ndarray and value.dtype == np.float64:
        arr = value  # the common case in control loops: no conversion, no copy
    else:
        if isinstance(value, (str, bytes, dict)) or _complex(value):
            raise SolverInputError(f"{what}: expected real numbers, found {_short(value)}")
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise SolverInputError(f"{what}: expected numbers, found {_short(value)}") from None
    if not all_finite(arr.ravel()):  # ravel: C-contiguous (a compiled twin reads it unchecked)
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
        self._q_shape = (self.dof,)
        # bound once: ik looks it up at control-loop rates; a compiled twin's unchecked entry point
        # (the facade passes it only arrays of the right dtype, layout and shape)
        self._kernels = getattr(module, "_UNCHECKED", module)
        # replaced by the compiled entry point after the first solve (_first_solve_into)
        self._solve_into = self._first_solve_into if self._kernels is module else self._kernels.solve_into
        self._all_finite, self._poses_ok, self._first_outside = _checks(module)
        self._ws = np.empty(module.WORKSPACE_SIZE)  # the loop's work space, reused by every ik call
        self._info = self._ws[:8]  # the loop writes its info vector here
        self._options_memo = {}  # per robot: params carry this robot's task weights
        # the start when none is given: mid-limits, 0 for continuous joints (TRAC-IK's seed); only read
        self._mid_q0 = np.where(self.continuous, 0.0, 0.5 * (self.lower + self.upper))
        self._no_history = np.empty((0, self.dof + 1))  # zero rows: nothing is ever written

    def __repr__(self):
        return f"<ikgen.Robot {self.name!r}: {self.dof} joints, task {self.task} {self.task_names}>"

    def _first_solve_into(self, *args):
        """The first solve goes through numba's dispatcher (which compiles solve_into or loads it
        from the cache); later ones call the compiled entry point of that signature directly,
        skipping the dispatcher's type resolution of 7 arrays (~0.2 us a call). The facade
        passes only arrays of the types of that signature (float64 / int64, C-contiguous), which
        is what made the dispatcher pick it."""
        dispatcher = self.module.solve_into
        dispatcher(*args)
        overloads = getattr(dispatcher, "overloads", None)  # None: NUMBA_DISABLE_JIT, a plain function
        if overloads is not None:
            signature = tuple(dispatcher.typeof_pyval(a) for a in args)
            compiled = overloads.get(signature)
            if compiled is not None:
                self._solve_into = compiled.entry_point
                return
        self._solve_into = dispatcher

    # -- kinematics ------------------------------------------------------------------------------
    def _q(self, q, what="q"):
        arr = _as_float_array(q, what, self._all_finite)
        if arr.shape != (self.dof,):
            raise SolverInputError(f"{what}: expected {self.dof} joint values {self.joint_names}, "
                                   f"found shape {arr.shape}")
        return np.ascontiguousarray(arr)

    def fk(self, q) -> np.ndarray:
        """Task value at q: T_base_tool (4, 4) for pose robots, mu (m,) otherwise."""
        out = np.empty(self._fk_shape)
        self._kernels.fk(self._q(q), out)
        return out

    def jacobian(self, q) -> np.ndarray:
        """(m, n) Jacobian: d(mu)/dq, or the geometric Jacobian in the base frame [v; omega]."""
        out = np.empty((self.task_dim, self.dof))
        self._kernels.jacobian(self._q(q), out)
        return out

    def points(self, q) -> np.ndarray:
        """(k, d) positions of the drawable points (joint origins, tool) at q."""
        out = np.empty(self.module.POINTS_SHAPE)
        self._kernels.points(self._q(q), out)
        return out

    def within_limits(self, q) -> bool:
        q = np.asarray(q, dtype=float)
        return bool(np.all(self.continuous | ((q >= self.lower) & (q <= self.upper))))

    def random_q(self, rng) -> np.ndarray:
        """A configuration drawn uniformly within the limits (continuous joints in [-pi, pi))."""
        return rng.uniform(self.lower, self.upper)

    # -- inverse kinematics ------------------------------------------------------------------------
    def _target(self, target, weights):
        arr = np.ascontiguousarray(_as_float_array(target, "target", self._all_finite))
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
            elif not self._poses_ok(arr.reshape(1, 4, 4)):
                raise SolverInputError("target: the rotation part is not orthonormal with det +1 "
                                       "(or the last row is not [0, 0, 0, 1])")
        elif arr.shape != (m,):
            raise SolverInputError(f"target: expected {m} values {self.task_names}, found shape {arr.shape}")
        return arr, self._weights(weights, w)

    def _weights(self, weights, w):
        if weights is None:
            return w  # all ones, or position-only: valid by construction
        m = self.task_dim
        wa = _as_float_array(weights, "weights", self._all_finite)
        if wa.shape != (m,) or np.any(wa < 0):
            raise SolverInputError(f"weights: expected {m} non-negative values {self.task_names}, "
                                   f"found {_short(wa.tolist())}")
        w = w * wa
        if not np.any(w > 0):
            raise SolverInputError("weights: at least one task component must have a positive weight")
        return w

    def _guess(self, q0):
        if q0 is None:
            return self._mid_q0.copy()
        q = self._q(q0, "q0")
        i = self._first_outside(q.reshape(1, -1), self.lower, self.upper, self.continuous)
        if i >= 0:
            raise SolverInputError(f"q0: {self.joint_names[i]} = {q[i]:.6g} is outside its limits "
                                   f"[{self.lower[i]:.6g}, {self.upper[i]:.6g}]")
        return q

    def _options(self, *key):
        """Validated (params, iparams) arrays for the loop, memoised: a control loop calls ik with
        the same options every time, and validating them costs more than a solve. The arrays are
        only read by the loop; callers that change one copy it first."""
        try:
            return self._options_memo[key]
        except KeyError:
            pass
        except TypeError:  # an unhashable option (e.g. an array as tol): validate, do not memoise
            return self._check_options(*key)
        value = self._check_options(*key)
        if len(self._options_memo) > 1024:
            self._options_memo.clear()
        self._options_memo[key] = value
        return value

    def _check_options(self, method, tol, max_iter, max_restarts, seed, frame, damping, step_max, attempt_iter,
                       timeout, history=False, start_table=True, closed_form=True):
        """Validated (params, iparams) arrays for the loop (see ikgen.runtime.loop)."""
        if not isinstance(method, str) or method not in METHODS:
            raise SolverInputError(f"method: {_short(method)} is not one of: {', '.join(METHODS)}"
                                   + (did_you_mean(method, METHODS) if isinstance(method, str) else ""))
        if not isinstance(frame, str) or frame not in FRAMES:
            raise SolverInputError(f"frame: {_short(frame)} is not one of: {', '.join(FRAMES)}")
        for name, value in (("tol", tol), ("damping", damping), ("step_max", step_max)):
            if not (_is_real(value) and math.isfinite(value) and value > 0):
                raise SolverInputError(f"{name}: expected a positive finite number, found {_short(value)}")
        if timeout is not None and not (_is_real(timeout) and math.isfinite(timeout) and timeout > 0):
            raise SolverInputError(f"timeout: expected a positive number of seconds or None, found {_short(timeout)}")
        newton = method == "newton"
        max_iter = (100 if newton else DLS_MAX_ITER) if max_iter is None else max_iter
        max_restarts = (0 if newton else DLS_MAX_RESTARTS) if max_restarts is None else max_restarts
        for name, value in (("max_iter", max_iter), ("max_restarts", max_restarts), ("attempt_iter", attempt_iter)):
            if not _is_int(value) or not 0 <= value <= MAX_ITER:
                raise SolverInputError(f"{name}: expected an integer from 0 to {MAX_ITER}, found {_short(value)}")
        if not _is_int(seed) or not -2**63 <= seed < 2**63:
            raise SolverInputError(f"seed: expected an integer (64-bit), found {_short(seed)}")
        for name, value in (("start_table", start_table), ("closed_form", closed_form)):
            if not isinstance(value, (bool, np.bool_)):
                raise SolverInputError(f"{name}: expected True or False, found {_short(value)}")
        if history and max_iter + max_restarts + 1 > MAX_HISTORY_ROWS:
            raise SolverInputError(f"history: max_iter + max_restarts is {max_iter + max_restarts}; at most "
                                   f"{MAX_HISTORY_ROWS - 1} with history=True (lower max_iter)")
        # the loop's packed options, then the task weights (unit here; _with_weights sets others)
        params = np.concatenate([[tol, damping, step_max, timeout or 0.0], np.ones(self.task_dim)])
        iparams = np.array([METHODS[method], max_iter, max_restarts, seed, FRAMES[frame], attempt_iter,
                            _codes.AID_WRAP_TURNS | (_codes.AID_START_TABLE if start_table else 0)
                            | (_codes.AID_CLOSED_FORM if closed_form else 0)],
                           dtype=np.int64)
        return params, iparams

    def ik(self, target, q0=None, method="dls", tol=1e-10, max_iter=None, max_restarts=None, seed=0,
           weights=None, frame="base", history=False, damping=0.1, step_max=3.0,
           attempt_iter=50, timeout=None, start_table=True, closed_form=True) -> IKResult:
        """Solve fk(q) = target.

        target: (m,) for vector tasks; for pose robots a (4, 4) T_base_tool or a (3,) position.
        q0: (n,) start (default: mid-limits, 0 for continuous joints). method: "dls" (damped
        least squares, default) or "newton" (the lecture: q += J^-1 dmu). tol: on every
        |dmu_i| (vector) or on the position (m) and rotation (rad) error norms (pose).
        max_iter: total iterations over all starts (newton 100, dls 5000). max_restarts: restarts
        after a failed start (newton 0, dls 500): the start table's next nearest rows, then random
        draws within limits, reproducible through seed. timeout: wall-time budget in seconds for
        the restarts (None: iterations only).
        weights: (m,) per-component weights, 0 masks a component. frame: "base" or "tool", the
        frame of the pose error (and of the weights). history: keep every iterate.
        DLS tuning: damping is lambda0 in lambda = lambda0 * mu * |W e|^2 / 2 (mu doubles while
        the error grows); step_max caps each joint's move per iteration (rad or m); attempt_iter
        is the iterations one start may take before a restart.
        start_table (dls): start from the nearest entry of the module's table of precomputed
        configurations (START_Q, 128 rows) when its pose is nearer the target than q0's, and
        restart from the next nearest before random draws; False: the first start is always q0.
        Either way an iterate that passes a limit of a joint whose limits span a full turn (and
        whose FK repeats every turn, module.WRAPS) moves a turn back inside rather than stopping
        at the limit: the same pose, within the limits.
        closed_form (dls, full-pose targets): for arms with a closed-form IK (module.CLOSED_FORM, e.g.
        the UR family) start from its exact answer nearest q0 within the limits (the loop
        confirms it by FK, usually in no iteration); False: numeric starts only."""
        key = (method, tol, max_iter, max_restarts, seed, frame, damping, step_max, attempt_iter, timeout, history,
               start_table, closed_form)
        try:  # the memo inline: this line runs at control-loop rates
            params, iparams = self._options_memo[key]
        except (KeyError, TypeError):
            params, iparams = self._options(*key)
        # Fast path for control loops: C-contiguous float64 arrays of the right shape go straight to
        # the jitted call, which checks finiteness, the rotation and the limits itself (status
        # invalid_input); only then is the Python validation run, to say what was wrong.
        if (type(target) is np.ndarray and target.dtype is _F64 and target.shape == self._fk_shape
                and target.flags.c_contiguous and weights is None):
            target_arr = target
        else:
            target_arr, w = self._target(target, weights)
            params = _with_weights(params, w)
        if q0 is None:
            q0_arr = self._mid_q0
        elif (type(q0) is np.ndarray and q0.dtype is _F64 and q0.shape == self._q_shape
              and q0.flags.c_contiguous):
            q0_arr = q0
        else:
            q0_arr = self._guess(q0)
        q_out = np.empty(self.dof)
        hist = np.empty((int(iparams[1] + iparams[2] + 1), self.dof + 1)) if history else self._no_history
        ws = self._ws  # reused: the jitted call holds the GIL, so no two solves share it at once
        self._solve_into(target_arr, q0_arr, params, iparams, q_out, ws, hist)
        info = self._info.tolist()
        if info[0] == _INVALID:
            self._target(target, weights)
            self._guess(q0)
            raise SolverInputError("target or q0: not finite, not a proper pose, or outside the limits")
        if history:
            k = int(info[6])
            return _result(q_out, info, hist[:k, :self.dof].copy(), hist[:k, self.dof].copy())
        return _result(q_out, info)

    # -- many problems -----------------------------------------------------------------------------
    def _targets(self, targets, weights):
        """(N, ...) validated targets and the (m,) weights shared by all of them."""
        arr = np.ascontiguousarray(_as_float_array(targets, "targets", self._all_finite))
        m = self.task_dim
        w = np.ones(m)
        if self.task == "pose":
            if arr.ndim == 2 and arr.shape[1] == 3:
                T = np.tile(np.eye(4), (arr.shape[0], 1, 1))
                T[:, :3, 3] = arr
                arr = T
                w[3:] = 0.0
            elif arr.ndim != 3 or arr.shape[1:] != (4, 4):
                raise SolverInputError(f"targets: expected (N, 4, 4) poses or (N, 3) positions, found shape {arr.shape}")
            elif not self._poses_ok(arr):
                raise SolverInputError("targets: a rotation part is not orthonormal with det +1 "
                                       "(or a last row is not [0, 0, 0, 1])")
        elif arr.ndim != 2 or arr.shape[1] != m:
            raise SolverInputError(f"targets: expected (N, {m}) values {self.task_names}, found shape {arr.shape}")
        return arr, self._weights(weights, w)

    def _guesses(self, q0, count):
        if q0 is None:
            return np.tile(self._mid_q0, (count, 1))
        arr = _as_float_array(q0, "q0", self._all_finite)
        if arr.shape == (self.dof,):
            arr = np.tile(arr, (count, 1))
        if arr.shape != (count, self.dof):
            raise SolverInputError(f"q0: expected ({self.dof},) or ({count}, {self.dof}) joint values, "
                                   f"found shape {arr.shape}")
        arr = np.ascontiguousarray(arr)
        k, i = divmod(self._first_outside(arr, self.lower, self.upper, self.continuous), self.dof)
        if k >= 0:
            raise SolverInputError(f"q0: {self.joint_names[i]} = {arr[k, i]:.6g} is outside its limits "
                                   f"[{self.lower[i]:.6g}, {self.upper[i]:.6g}]")
        return arr

    def ik_batch(self, targets, q0=None, method="dls", tol=1e-10, max_iter=None, max_restarts=None, seed=0,
                 weights=None, frame="base", damping=0.1, step_max=3.0, attempt_iter=50,
                 threads=None, progress=None, start_table=True, closed_form=True) -> BatchResult:
        """Solve many independent problems in parallel over the machine's cores (numba prange).

        targets: (N, 4, 4) or (N, 3) for pose robots, (N, m) otherwise; q0: None, (n,) or (N, n).
        Problem i seeds its restarts with seed + i, so answers are identical for any thread count.
        threads: numba threads to use (default: all). progress: optional callable(done, total),
        e.g. ``ikgen.progress.Progress("ik")``; the batch then runs in chunks of 4096 problems.
        Options as for :meth:`ik` (no timeout)."""
        params, iparams = self._options(method, tol, max_iter, max_restarts, seed, frame, damping, step_max,
                                        attempt_iter, None, False, start_table, closed_form)
        target_arr, w = self._targets(targets, weights)
        params = _with_weights(params, w)
        q0_arr = self._guesses(q0, target_arr.shape[0])
        count = target_arr.shape[0]
        q_out = np.empty((count, self.dof))
        info = np.empty((count, 8))
        if count:
            import numba  # the batch solver is numba's parallel code, also for a compiled twin

            previous = numba.get_num_threads()
            if threads is not None:
                if not _is_int(threads) or not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
                    raise SolverInputError(f"threads: expected an integer from 1 to "
                                           f"{numba.config.NUMBA_NUM_THREADS}, found {_short(threads)}")
                numba.set_num_threads(threads)
            try:
                step = 4096 if progress else count
                for start in range(0, count, step):
                    if progress:
                        progress(start, count)
                    stop = min(start + step, count)
                    chunk = iparams.copy()
                    chunk[3] = iparams[3] + start  # problem i still seeds with seed + i
                    self.module.solve_batch_into(target_arr[start:stop], q0_arr[start:stop], params, chunk,
                                                 q_out[start:stop], info[start:stop])
                if progress:
                    progress(count, count)
            finally:
                numba.set_num_threads(previous)
        return BatchResult(**_batch_fields(q_out, info))

    def ik_path(self, targets, q0, max_step=0.5, method="dls", tol=1e-10, max_iter=None, max_restarts=None,
                seed=0, weights=None, frame="base", damping=0.1, step_max=3.0, attempt_iter=50) -> PathResult:
        """Solve a sequence of targets, warm-starting each from the previous answer so that the
        solutions stay on one branch (no elbow flips) and joint motion stays continuous.

        targets: as for :meth:`ik_batch`; q0: (n,) the configuration the path starts from.
        A step is reported in ``PathResult.jumps`` when it could not be solved from the previous
        answer (a random restart was needed), or when a joint moves by more than ``max_step``
        (rad or m). Continuous joints are unwrapped, so their values never jump by 2 pi."""
        if not (_is_real(max_step) and max_step > 0):
            raise SolverInputError(f"max_step: expected a positive number, found {_short(max_step)}")
        params, iparams = self._options(method, tol, max_iter, max_restarts, seed, frame, damping, step_max,
                                        attempt_iter, None)
        target_arr, w = self._targets(targets, weights)
        params = _with_weights(params, w)
        previous = self._guess(q0)
        count = target_arr.shape[0]
        q_out = np.empty((count, self.dof))
        info = np.empty((count, 8))
        iparams = iparams.copy()
        warm = iparams.copy()
        warm[2] = 0  # first try: from the previous answer only (not from the start table)
        warm[6] = 0  # no start table, and clamped at the limits: a turn back would be a jump
        hist = self._no_history
        ws = self._ws
        jumps = []
        for k in range(count):
            self._solve_into(target_arr[k], previous, params, warm, q_out[k], ws, hist)
            restarted = self._info[0] != _CONVERGED
            if restarted:
                iparams[3] = seed + k
                self._solve_into(target_arr[k], previous, params, iparams, q_out[k], ws, hist)
            info[k] = self._info
            # continuous joints: the representative nearest the previous value
            delta = np.where(self.continuous, (q_out[k] - previous + np.pi) % (2 * np.pi) - np.pi,
                             q_out[k] - previous)
            q_out[k] = previous + delta
            if restarted or np.max(np.abs(delta)) > max_step:
                jumps.append(k)
            previous = q_out[k].copy()
        return PathResult(**_batch_fields(q_out, info), jumps=jumps)

    def ik_all(self, target, attempts=64, seed=0, tol=1e-10, weights=None, frame="base",
               distinct_tol=1e-6, max_iter=None) -> list:
        """The distinct solutions found from ``attempts`` random starts within the limits, each
        verified by FK and within limits, sorted by their joint values. The starts run one after
        another in one jitted call each (64 take well under a millisecond), so ik_all needs no
        parallel kernel: nothing more to compile, and a compiled twin runs it without numba.

        Revolute joints are compared modulo 2 pi (q and q + 2 pi are one configuration of the arm);
        two solutions are distinct when some joint differs by more than ``distinct_tol``."""
        if not _is_int(attempts) or not 1 <= attempts <= 100_000:
            raise SolverInputError(f"attempts: expected an integer from 1 to 100000, found {_short(attempts)}")
        target_arr, w = self._target(target, weights)
        rng = np.random.default_rng(seed)
        starts = np.array([self.random_q(rng) for _ in range(attempts)])
        params, iparams = self._options("dls", tol, 100 if max_iter is None else max_iter, 0, seed, frame, 0.1, 3.0,
                                        50, None, False, False)  # one start each, never the table
        params = _with_weights(params, w)  # w carries the mask of a position-only target
        q_out = np.empty((attempts, self.dof))
        info = np.empty((attempts, 8))
        for i in range(attempts):
            self._solve_into(target_arr, starts[i], params, iparams, q_out[i], self._ws, self._no_history)
            info[i] = self._info
        batch = BatchResult(**_batch_fields(q_out, info))
        found = []
        revolute = np.array([t == "revolute" for t in self.module.JOINT_TYPES])
        for i in np.flatnonzero(batch.converged):
            q = batch.q[i]
            if not self.within_limits(q) or not self._verify(q, target_arr, w, tol):
                continue
            if any(np.all(np.abs(np.where(revolute, (q - other.q + np.pi) % (2 * np.pi) - np.pi, q - other.q))
                          <= max(distinct_tol, 10 * tol)) for other in found):
                continue
            found.append(IKResult(q=q.copy(), converged=True, status="converged", iterations=int(batch.iterations[i]),
                                  restarts=0, error=float(batch.error[i]), position_error=float(batch.position_error[i]),
                                  orientation_error=float(batch.orientation_error[i])))
        found.sort(key=lambda r: tuple(np.round(r.q, 9)))
        return found

    def _verify(self, q, target, weights, tol):
        """Independent check of an answer: FK at q against the target, in numpy."""
        from ikgen.runtime.lie import rotation_error

        value = self.fk(q)
        if self.task == "pose":
            pos_ok = weights[:3].max() == 0 or np.linalg.norm((target[:3, 3] - value[:3, 3])[weights[:3] > 0]) < tol
            rot_ok = weights[3:].max() == 0 or rotation_error(target[:3, :3], value[:3, :3]) < tol
            return bool(pos_ok and rot_ok)
        return bool(np.all(np.abs(target - value)[weights > 0] < tol))


@dataclass
class BatchResult:
    """Answers to N problems. q: (N, n); status, iterations, restarts: (N,) integers (status codes
    index ``STATUS_NAMES``); error, position_error, orientation_error: (N,)."""

    q: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    restarts: np.ndarray
    error: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray

    @property
    def converged(self) -> np.ndarray:
        return self.status == _codes.CONVERGED

    @property
    def status_names(self) -> list:
        return [_codes.STATUS_NAMES[s] for s in self.status]


@dataclass
class PathResult(BatchResult):
    """A solved trajectory: BatchResult fields plus ``jumps``, the indices of the steps where
    continuity could not be kept (see :meth:`Robot.ik_path`)."""

    jumps: list = field(default_factory=list)

    @property
    def continuous(self) -> bool:
        return not self.jumps and bool(self.converged.all())


STATUS_NAMES = _codes.STATUS_NAMES


def _with_weights(params, weights):
    """params with its task weights (entries 4:) replaced; the memoised array is never changed."""
    if np.array_equal(params[4:], weights):
        return params
    params = params.copy()
    params[4:] = weights
    return params


def _batch_fields(q_out, info):
    """BatchResult fields from the loop's (N, n) answers and (N, 8) info rows."""
    return dict(q=q_out, status=info[:, 0].astype(np.int64), iterations=info[:, 1].astype(np.int64),
                restarts=info[:, 2].astype(np.int64), error=info[:, 3].copy(),
                position_error=info[:, 4].copy(), orientation_error=info[:, 5].copy())

_F64 = np.dtype(np.float64)  # builtin dtypes are singletons: an identity test is the cheapest check
_CONVERGED = float(_codes.CONVERGED)  # the info vector's status, as the float ik reads it back
_INVALID = float(_codes.INVALID)
_STATUS_BY_CODE = {float(code): name for code, name in enumerate(_codes.STATUS_NAMES)}
DLS_MAX_ITER = 5000
DLS_MAX_RESTARTS = 500


def _checks(module):
    """(all_finite, poses_ok, first_outside) for a robot's module: a compiled twin carries its
    own (``_CHECKS``); a generated module uses the jitted ones of ikgen.runtime.lie (numba is
    imported by the module already)."""
    checks = getattr(module, "_CHECKS", None)
    if checks is not None:
        return checks
    from ikgen.runtime import lie

    return lie.all_finite, lie.poses_ok, lie.first_outside
