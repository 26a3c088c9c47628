"""Robot: the Python facade over a generated module (or its compiled twin).

fk, jacobian and points evaluate the module's kernels (``kinematics``); ik, ik_batch, ik_path and ik_all check
their inputs (``inputs``), take their settings as one ``IKOptions`` (``options``; keyword
arguments are a shorthand) and make one jitted call per problem. Bad requests raise
:class:`~ikgen.errors.SolverInputError`; not converging is a result (``results``). A control
loop binds its options once (``solver``, ``ik_into``; ``bound``) and writes answers into its own
arrays (``fk_into``, ``jacobian_into``). Every method may be called from several threads at once:
a robot's only mutable state is its memo of options and its pool of work spaces (``bound``).

This module does not import numba: a robot backed by a compiled twin (``ikgen.runtime.twin``)
starts without it. The jitted checks come from the robot's module (``_CHECKS`` of a twin, or
the ones of ``ikgen.runtime.lie``).
"""
from __future__ import annotations

import math

import numpy as np

from ikgen._text import short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime import all_solutions as _all_solutions
from ikgen.runtime import codes
from ikgen.runtime.angles import wrap_angles
from ikgen.runtime.bound import FirstCall, Solver, make_workspace, refusing_division_by_zero
from ikgen.runtime.choice import solve_accepted
from ikgen.runtime.inputs import joint_values, module_checks, start_array, target_array, task_weights
from ikgen.runtime.kinematics import Kinematics
from ikgen.runtime.options import (DEFAULT_OPTIONS, OPTION_NAMES, IKOptions, check_max_step, check_threads,
                                   keyword_items, merged, offset_seed)
from ikgen.runtime.results import AllSolutions, BatchResult, IKResult, PathResult

_CONVERGED = float(codes.CONVERGED)
# what each many-problem method takes of the options as keywords (the others do not apply there)
_BATCH_OPTIONS = tuple(name for name in OPTION_NAMES if name not in ("timeout", "history"))
_MEMO_SIZE = 1024
_UNSET = object()  # no such keyword in the last call


def _hashable(changes: dict) -> bool:
    try:
        hash(tuple(changes.values()))
    except TypeError:
        return False
    return True


def _without_timeout(options: IKOptions) -> IKOptions:
    """options for a method that solves many problems: no time budget, no history."""
    return options.replace(timeout=None, history=False) if options.timeout is not None or options.history else options


class Robot(Kinematics):
    """A robot backed by a generated module (``ikgen.load`` or ``generated.<name>.robot``).

    Attributes: name, dof, joint_names, lower/upper (n,) limits, continuous (n,) bool,
    task ("vector", "pose" or "position"), task_names, task_dim, module, checks (the module's
    jitted input checks), default_q0 (n,) the start when none is given."""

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
        self.checks = module_checks(module)
        # mid-limits, 0 for continuous joints (TRAC-IK's seed); only read
        self.default_q0 = np.where(self.continuous, 0.0, 0.5 * (self.lower + self.upper))
        self._fk_shape = (4, 4) if self.task == "pose" else (self.task_dim,)
        self._vector_task = len(self._fk_shape) == 1  # FK expressions can leave their domain: outputs checked
        self._q_shape = (self.dof,)
        self._jac_shape = (self.task_dim, self.dof)
        # The kernels the facade calls, bound once (fk and ik run at control-loop rates). A compiled
        # twin's are its unchecked entry points; a jitted module's go through numba's dispatcher
        # once (FirstCall), then straight to the compiled entry point of that signature. Either way
        # the facade passes them only arrays of the right dtype, layout and shape.
        # fk_if_finite / jacobian_if_finite and solve_at (the kernels with the facade's checks in the
        # same compiled call, the solve's work arrays passed by address) when the module has them.
        kernels = getattr(module, "_UNCHECKED", None)
        if kernels is None:
            self._fk = FirstCall(self, "_fk", module.fk)
            self._jacobian = FirstCall(self, "_jacobian", module.jacobian)
            self._points = FirstCall(self, "_points", module.points)
            self._finite = FirstCall(self, "_finite", self.checks.all_finite)
            self._first_solve_into = FirstCall(self, "_solve_into", module.solve_into)
            self._solve_into = self._first_solve_into
            checked = [getattr(module, name, None) for name in ("fk_if_finite", "jacobian_if_finite", "solve_at")]
            self._fk_if_finite, self._jacobian_if_finite, self._solve_at = (
                None if f is None else FirstCall(self, attr, f)
                for f, attr in zip(checked, ("_fk_if_finite", "_jacobian_if_finite", "_solve_at")))
        else:
            self._fk, self._jacobian, self._points = kernels.fk, kernels.jacobian, kernels.points
            self._finite = self.checks.all_finite
            self._solve_into = self._first_solve_into = kernels.solve_into
            self._fk_if_finite = getattr(kernels, "fk_if_finite", None)
            self._jacobian_if_finite = getattr(kernels, "jacobian_if_finite", None)
            self._solve_at = getattr(kernels, "solve_at", None)
        if self._fk_if_finite is None:  # a module generated without them: the check, then the kernel
            self._fk_if_finite = lambda q, out: bool(self._finite(q)) and self._fk(q, out) is None
        if self._jacobian_if_finite is None:
            self._jacobian_if_finite = lambda q, out: bool(self._finite(q)) and self._jacobian(q, out) is None
        # the loop's work spaces: a solve takes one from this pool and gives it back (bound.py)
        self._workspaces = []
        self._no_history = np.empty((0, self.dof + 1))  # zero rows: nothing is ever written
        # options (or (options, keyword items)) -> their Solver (packed params, iparams): per robot,
        # as params carry this robot's checked task weights
        self._solvers = {}
        self._default = self._solver_of(DEFAULT_OPTIONS)
        # the last options object (and keywords) of ik and of ik_into, with its Solver: each is read
        # and replaced as a whole, so threads always see a matching pair
        self._last_options = (DEFAULT_OPTIONS, self._default)
        self._last_keywords = (None, {}, self._default)
        self._last_into = (DEFAULT_OPTIONS, self._default)
        # (options, locked joint names, other keywords) -> (Solver, offset, joint indices): ik's lock
        # whose values change call by call (_ik_relocked)
        self._relock = {}

    def __repr__(self):
        return f"<ikgen.Robot {self.name!r}: {self.dof} joints, task {self.task} {self.task_names}>"

    def _new_workspace(self):
        return make_workspace(self.module.WORKSPACE_SIZE, self.dof)

    @property
    def _ws(self):
        """The work space this thread's next solve takes from the pool (tests poison it)."""
        if not self._workspaces:
            self._workspaces.append(self._new_workspace())
        return self._workspaces[-1][0]

    def within_limits(self, q) -> bool:
        """True when every joint of q (n,) is within its limits (continuous joints always are)."""
        q = joint_values(self, q)
        return bool(np.all(self.continuous | ((q >= self.lower) & (q <= self.upper))))

    def random_q(self, rng) -> np.ndarray:
        """A configuration drawn uniformly within the limits (continuous joints in [-pi, pi));
        rng: a numpy Generator (``np.random.default_rng(seed)``)."""
        if not isinstance(rng, np.random.Generator):
            raise SolverInputError(f"rng: expected a numpy Generator (np.random.default_rng(seed)), "
                                   f"found {short_repr(rng)}")
        return rng.uniform(self.lower, self.upper)

    # -- options -----------------------------------------------------------------------------------
    def _solver_of(self, options: IKOptions) -> Solver:
        """The Solver of options for this robot (its packed params and iparams), memoised."""
        try:
            return self._solvers[options]
        except KeyError:
            pass
        params, iparams = options.to_arrays(self.task_dim, self)
        if options.weights is not None:
            params[4:4 + self.task_dim] = task_weights(self, options.weights)
        solver = Solver(self, options, params, iparams, solve=self._solve_into, solve_at=self._solve_at,
                        workspaces=self._workspaces, new_workspace=self._new_workspace, with_target=self._with_target,
                        no_history=self._no_history)
        return self._remember(options, solver)

    def _remember(self, key, value, memo=None):
        """memo[key] = value (memo: the options memo by default), the memo emptied once it holds
        _MEMO_SIZE entries; value."""
        memo = self._solvers if memo is None else memo
        if len(memo) >= _MEMO_SIZE:
            memo.clear()
        try:
            memo[key] = value
        except TypeError:  # a keyword value that cannot be hashed (e.g. weights as a list)
            pass
        return value

    def _solver_for(self, options, changes, caller="ik") -> Solver:
        """The memoised Solver of ``options`` with keyword ``changes``."""
        if not changes:
            if options is None:
                return self._default
            key = options
        else:
            key = (options, *keyword_items(changes))
        try:
            return self._solvers[key]
        except (KeyError, TypeError):
            return self._remember(key, self._solver_of(merged(options, changes, caller)))

    def solver(self, options: IKOptions | None = None, **changes) -> Solver:
        """IK with these options bound (validated and packed now, once): the form for a control
        loop. ``solver(target, q0=None, q_out=None)`` returns what ``ik`` returns, bit for bit;
        ``solver.into(target, q0, q_out)`` writes q into q_out and returns the status code,
        allocating nothing. options / keywords as for :meth:`ik`. See
        :class:`~ikgen.runtime.bound.Solver` for what each call allocates, and a loop::

            solver = robot.solver(tol=1e-9)
            q = robot.default_q0.copy()
            while running:
                if solver.into(read_target(), q, q) != 0:  # q: the answer, updated in place
                    handle_miss()
        """
        return self._solver_for(options, changes, "solver")

    def packed_options(self, options: IKOptions | None = None, **changes) -> tuple[np.ndarray, np.ndarray]:
        """(params, iparams): the loop's arrays for these options, as ``ik`` passes them to
        ``module.solve_into`` (params[4:4 + m] holds the task weights). They are the memoised arrays
        themselves: copy them before changing an entry."""
        solver = self._solver_for(options, changes, "packed_options")
        return solver.params, solver.iparams

    def prepare(self, target, options: IKOptions | None = None, **changes):
        """(target, params, iparams): the arrays ``ik`` passes to ``module.solve_into`` for this
        target (any accepted form) and these options; params[4:4 + m] holds the task weights (with the
        mask of a position-only target). Possibly the memoised arrays: copy before changing them."""
        solver = self._solver_for(options, changes, "prepare")
        target_arr, params = self._with_target(solver.params, target)
        return target_arr, params, solver.iparams

    def _with_target(self, params, target, batch=False):
        """(target array, params) for a target in any form: checked, converted, and params with
        the mask of a position-only target applied (a copy then; the memoised one is kept)."""
        target_arr, mask = target_array(self, target, batch)
        if mask is None:
            return target_arr, params
        weights = params[4:4 + self.task_dim]
        w = task_weights(self, None if np.all(weights == 1.0) else weights, mask)
        params = params.copy()
        params[4:4 + self.task_dim] = w
        return target_arr, params

    # -- inverse kinematics ------------------------------------------------------------------------
    def ik(self, target, q0=None, *, options: IKOptions | None = None, **changes) -> IKResult:
        """Solve fk(q) = target.

        target: (m,) for vector tasks; for pose robots a (4, 4) T_base_tool or a (3,) position.
        q0: (n,) start (default: mid-limits, 0 for continuous joints). options: an
        :class:`~ikgen.runtime.options.IKOptions` (default: ``IKOptions()``); keyword arguments
        are its fields (``ik(T, tol=1e-9)`` is ``ik(T, options=IKOptions(tol=1e-9))``) and
        override those of ``options`` when both are given. Safe to call from several threads.

        A C-contiguous float64 target of the task's shape and q0 of (n,) go straight to the
        compiled call, which checks finiteness, the rotation and the limits itself; only when it
        reports invalid input does the Python validation run, to say what was wrong. For the
        calls of a control loop, :meth:`solver` and :meth:`ik_into` skip the options step and the
        allocations.

        Which answer: rest / rest_weight / limit_margin (null-space refinement toward a posture
        or away from the limits), locked ({joint name: value}), max_step (bound on the largest
        joint move from q0) are IKOptions fields (docs/redundancy.md). ``accept``: a function
        q -> bool; an answer it refuses makes the solver continue with its next start (status
        "rejected" when it refuses all); not an IKOptions field, so ``ik`` only."""
        # A control loop calls ik with the same options every time: the last ones are recognised
        # by identity without building a memo key; any others come from the memo.
        if changes:
            if "accept" in changes:  # Python between the jitted starts (runtime/choice.py)
                accept = changes.pop("accept")
                if accept is not None:
                    return solve_accepted(self, target, q0, options, changes, accept)
            # the same keyword values as the last call, by identity (a literal such as tol=1e-10 is
            # the same object each call; identity also means the same type); only immutable values
            # are remembered, as an array or a list could change in place before the next call
            last_options, last_changes, solver = self._last_keywords
            if last_options is not options or len(last_changes) != len(changes):
                solver = None
            else:
                for name, value in changes.items():
                    if last_changes.get(name, _UNSET) is not value:
                        solver = None
                        break
            if solver is None:
                locked = changes.get("locked")
                if type(locked) is dict and locked:  # a lock whose values may change call by call
                    return self._ik_relocked(target, q0, options, changes, locked)
                solver = self._solver_for(options, changes)
                if _hashable(changes):
                    self._last_keywords = (options, dict(changes), solver)
        elif options is None:
            solver = self._default
        else:
            last = self._last_options
            if last[0] is options:
                solver = last[1]
            else:
                solver = self._solver_for(options, changes)
                self._last_options = (options, solver)
        return solver.solve(target, q0)

    def _ik_relocked(self, target, q0, options, changes, locked) -> IKResult:
        """ik with locked={name: value, ...} among the keywords: the options of the same keywords
        and joint names are validated and packed once (the first values seen), and a call with other
        values writes them into a copy of those params (the only entries a lock value reaches,
        choice.choice_values' lock values), after the checks the options would make; anything that
        is not a plain float or int within the joint's limits takes the full path, which says why."""
        others = {name: value for name, value in changes.items() if name != "locked"}
        try:
            key = (options, tuple(locked), *keyword_items(others))
            entry = self._relock.get(key)
        except TypeError:  # a value that cannot be a key: the full path
            return self._solver_for(options, changes).solve(target, q0)
        if entry is None:
            solver = self._solver_for(options, changes)  # validates this lock (and the names)
            xo = 4 + self.task_dim + 2 * self.dof  # the lock values in params (choice.choice_values)
            index = tuple(self.joint_names.index(name) for name in locked)
            self._remember(key, (solver, xo, index), self._relock)
            return solver.solve(target, q0)
        solver, xo, index = entry
        params = None
        lower, upper, continuous = self.lower, self.upper, self.continuous
        for i, value in zip(index, locked.values()):
            kind = type(value)
            if kind is int:
                value = float(value)
            elif kind is not float:
                return self._solver_for(options, changes).solve(target, q0)
            if not (continuous[i] or lower[i] <= value <= upper[i]) or value != value or abs(value) == math.inf:
                return self._solver_for(options, changes).solve(target, q0)  # refused there, naming it
            if params is None:
                params = solver.params.copy()
            params[xo + i] = value
        return solver.solve(target, q0, None, params)

    def ik_into(self, target, q0, q_out, options: IKOptions | None = None) -> int:
        """Solve fk(q) = target from q0 (None: default_q0) and write q into ``q_out`` (a writeable
        C-contiguous float64 (n,) array, possibly q0 itself); the status code: 0
        (``codes.CONVERGED``) when converged, ``codes.STATUS_NAMES[code]`` names it. Nothing is
        allocated: no q, no result, no info list. The answer is ``ik``'s bit for bit; bad input
        raises ``ik``'s SolverInputError. For a warm-started control loop::

            q = robot.default_q0.copy()
            while running:
                status = robot.ik_into(read_target(), q, q)  # q: the answer, updated in place
        """
        if options is None:
            return self._default.into(target, q0, q_out)
        last = self._last_into
        if last[0] is not options:
            last = (options, self._solver_for(options, {}, "ik_into"))
            self._last_into = last
        return last[1].into(target, q0, q_out)

    @refusing_division_by_zero
    def ik_batch(self, targets, q0=None, *, threads=None, progress=None, options: IKOptions | None = None,
                 **changes) -> BatchResult:
        """Solve many independent problems in parallel over the machine's cores (numba prange).

        targets: (N, 4, 4) or (N, 3) for pose robots, (N, m) otherwise; q0: None, (n,) or (N, n).
        Problem i seeds its restarts with seed + i, so answers are identical for any thread count.
        threads: numba threads to use (default: all). progress: optional callable(done, total),
        e.g. ``ikgen.progress.Progress("ik")``; the batch then runs in chunks of 4096 problems.
        options / keywords as for :meth:`ik`, except timeout and history (not used here)."""
        solver = self._solver_of(_without_timeout(merged(options, changes, "ik_batch", _BATCH_OPTIONS)))
        params, iparams = solver.params, solver.iparams
        target_arr, params = self._with_target(params, targets, batch=True)
        count = target_arr.shape[0]
        q0_arr = start_array(self, q0, count)
        q_out = np.empty((count, self.dof))
        info = np.empty((count, 8))
        if count:
            import numba  # the batch solver is numba's parallel code, also for a compiled twin

            previous = numba.get_num_threads()
            threads = check_threads(threads, numba.config.NUMBA_NUM_THREADS)
            if threads is not None:
                numba.set_num_threads(threads)
            try:
                step = 4096 if progress else count
                for start in range(0, count, step):
                    if progress:
                        progress(start, count)
                    stop = min(start + step, count)
                    chunk = iparams.copy()
                    chunk[3] = offset_seed(int(iparams[3]), start)  # problem i still seeds with seed + i
                    self.module.solve_batch_into(target_arr[start:stop], q0_arr[start:stop], params, chunk,
                                                 q_out[start:stop], info[start:stop])
                if progress:
                    progress(count, count)
            finally:
                numba.set_num_threads(previous)
        return BatchResult.from_info(q_out, info)

    @refusing_division_by_zero
    def ik_path(self, targets, q0, max_step=0.5, *, options: IKOptions | None = None, **changes) -> PathResult:
        """Solve a sequence of targets, warm-starting each from the previous answer so that the
        solutions stay on one branch (no elbow flips) and joint motion stays continuous.

        targets: as for :meth:`ik_batch`; q0: (n,) the configuration the path starts from.
        A step is reported in ``PathResult.jumps`` when it could not be solved from the previous
        answer (a restart was needed), or when a joint moves by more than ``max_step`` (rad or m).
        Continuous joints are unwrapped, so their values never jump by 2 pi. options / keywords as
        for :meth:`ik`, except timeout and history (not used here); the warm first try of each
        step uses neither the start table nor its restarts. The ``max_step`` argument only reports
        jumps; the IKOptions field of the same name (``options=IKOptions(max_step=...)``) refuses
        answers farther than it from the previous one, as in :meth:`ik`."""
        max_step = check_max_step(max_step)
        solver = self._solver_of(_without_timeout(merged(options, changes, "ik_path", _BATCH_OPTIONS)))
        params, iparams = solver.params, solver.iparams
        target_arr, params = self._with_target(params, targets, batch=True)
        previous = start_array(self, q0)
        count = target_arr.shape[0]
        q_out = np.empty((count, self.dof))
        info = np.empty((count, 8))
        iparams = iparams.copy()
        seed = int(iparams[3])
        warm = iparams.copy()
        warm[2] = 0  # first try: from the previous answer only (not from the start table)
        warm[6] = 0  # no start table, and clamped at the limits: a turn back would be a jump
        hist = self._no_history
        ws, last, _, _ = self._new_workspace()  # this call's own: another thread's solves use theirs
        jumps = []
        for k in range(count):
            self._solve_into(target_arr[k], previous, params, warm, q_out[k], ws, hist)
            restarted = last[0] != _CONVERGED
            if restarted:
                iparams[3] = offset_seed(seed, k)
                self._solve_into(target_arr[k], previous, params, iparams, q_out[k], ws, hist)
            info[k] = last
            # continuous joints: the representative nearest the previous value
            delta = np.where(self.continuous, wrap_angles(q_out[k] - previous), q_out[k] - previous)
            q_out[k] = previous + delta
            if restarted or np.max(np.abs(delta)) > max_step:
                jumps.append(k)
            previous = q_out[k].copy()
        return PathResult.from_info(q_out, info, jumps=jumps)

    def ik_all(self, target, attempts=64, *, q0=None, metric="max", turns=False, accept=None, free=None,
               free_samples=None, distinct_tol=1e-6, options: IKOptions | None = None, **changes) -> AllSolutions:
        """Every configuration within the limits that reaches target, in one compiled call: an
        :class:`~ikgen.runtime.results.AllSolutions` (``.q`` (k, n), ``.complete``, ``.singular``;
        len / indexing / iteration give IKResult objects). See docs/ik_all.md.

        Arms with a classified closed form and a full-pose target: the closed form's answers, each
        polished and confirmed by the loop (``complete`` True unless an answer is singular).
        Others: ``attempts`` random starts within the limits (seeded by ``seed``), each one DLS
        start (no restarts or start table, damping 0.1, step_max 3.0, max_iter per start, None:
        100), ``complete`` False. Answers are confirmed by their FK at tol and the limits,
        de-duplicated (revolute joints modulo a turn; distinct when some joint differs by more than
        max(distinct_tol, 10 tol)); when none is found, ik's own solve from q0 is tried.

        q0: (n,) sort the answers by their distance to q0 in ``metric`` ("max": the largest
        single-joint move, "l2", or (n,) weights w: max_i w_i |q_i - q0_i|; continuous joints the
        short way round); without q0, lexicographic order. turns: a joint whose limits span more
        than a turn gives every turn-equivalent value (else the one nearest q0, or 0). accept:
        fn(q) -> bool keeps an answer. free: {joint name: value} locks a joint (7-DOF arms);
        free_samples=K (with free={name: None}) sweeps it over its range: the union. Of the
        options, tol, weights, frame, seed and max_iter apply. For a control loop,
        :meth:`all_solver` binds the settings once."""
        if free_samples is None:  # the bound settings' compiled call (all_at; all_free_at for one free joint)
            solver = _all_solutions.bound_solver(self, attempts, distinct_tol, turns, metric, options, changes)
            if free is None:
                return solver._solve(target, q0, accept)
            found = solver._solve_free(target, q0, accept, free)
            if found is not None:
                return found
        return _all_solutions.checked_ik_all(self, target, attempts, q0=q0, metric=metric, turns=turns, accept=accept,
                                             free=free, free_samples=free_samples, distinct_tol=distinct_tol,
                                             options=options, **changes)

    def all_solver(self, attempts=64, *, metric="max", turns=False, accept=None, distinct_tol=1e-6,
                   options: IKOptions | None = None, **changes):
        """:meth:`ik_all` with these settings checked and packed once (the form for a control loop):
        ``solver(target, q0=None)`` returns what ``ik_all(target, q0=q0, ...)`` returns;
        ``solver.into(target, q0, q_out)`` writes the answers into q_out (k_max, n), nearest q0
        first, and returns their number. See :class:`~ikgen.runtime.all_solutions.AllSolver`::

            solver = robot.all_solver()
            out = np.empty((8, robot.dof))
            k = solver.into(T, q_now, out)      # out[:k]: every answer, nearest q_now first
        """
        return _all_solutions.AllSolver(self, attempts, metric=metric, turns=turns, accept=accept,
                                        distinct_tol=distinct_tol, options=options, **changes)
