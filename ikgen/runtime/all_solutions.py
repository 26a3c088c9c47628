"""``Robot.ik_all``: every answer of one target, in one compiled call (``all_solutions_core``).

The Python side checks the request, packs it, takes a set of buffers from the robot's pool,
calls the generated module's ``all_into`` once (per value of a free joint) and builds one
:class:`~ikgen.runtime.results.AllSolutions` from the arrays it wrote. A plain request (a pose
array, q0 None or an array, one free joint's float value) skips the packing: ``AllSolver`` keeps
the settings packed and calls ``all_at`` (``all_free_at`` for the free joint) with the arrays by
address. An ``accept`` filter
then runs in Python on each answer. A robot on a compiled twin (no numba) runs the same method
with its ``solve_into`` start by start (``sampled_in_python``).

No numba here: the compiled call is the module's.
"""
from __future__ import annotations

import math

import numpy as np

from ikgen._text import short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime import layout
from ikgen.runtime.angles import wrap_angles
from ikgen.runtime.bound import compiled_entry, describe_array, divides_by_zero, refusing_division_by_zero
from ikgen.runtime.branches import BRANCH_FUNCTIONS
from ikgen.runtime.free_solutions import call_free, free_family, give_buffer, lockable, take_buffer
from ikgen.runtime.inputs import start_array
from ikgen.runtime.options import IKOptions, check_attempts, check_distinct_tol, keyword_items, merged, seed_rng
from ikgen.runtime.results import AllSolutions

ALL_OPTIONS = ("tol", "weights", "frame", "seed", "max_iter")
_METRICS = {"max": 0, "l2": 1}
_SUMMARY_EXTRA = 8
# room for a closed form's raw answers (the families' contract: layout.CLOSED_FORM_MAX_ANSWERS)
CLOSED_FORM_MAX_ANSWERS = getattr(layout, "CLOSED_FORM_MAX_ANSWERS", 16)


def _each_options(given: IKOptions) -> IKOptions:
    """One DLS start per candidate: no restarts, no start table, no closed-form start (the start is
    the candidate itself)."""
    return IKOptions(method="dls", tol=given.tol, max_iter=100 if given.max_iter is None else given.max_iter,
                     max_restarts=0, seed=given.seed, weights=given.weights, frame=given.frame, damping=0.1,
                     step_max=3.0, attempt_iter=50, start_table=False, closed_form=False)


def _full_options(given: IKOptions) -> IKOptions:
    """What ``ik`` would use for the same request (tol, weights, frame, seed, max_iter)."""
    return IKOptions(tol=given.tol, weights=given.weights, frame=given.frame, seed=given.seed,
                     **({} if given.max_iter is None else {"max_iter": given.max_iter}))


def _metric(robot, metric):
    """(code, weights (n,)) of a metric: "max", "l2" or per-joint weights (n,) >= 0."""
    if isinstance(metric, str):
        if metric not in _METRICS:
            raise SolverInputError(f"metric: expected 'max', 'l2' or {robot.dof} per-joint weights, found "
                                   f"{short_repr(metric)}")
        return _METRICS[metric], np.ones(robot.dof)
    try:
        w = np.asarray(metric, dtype=np.float64)
    except (TypeError, ValueError):
        w = None
    if w is None or w.shape != (robot.dof,) or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise SolverInputError(f"metric: expected 'max', 'l2' or {robot.dof} finite per-joint weights >= 0, "
                               f"found {short_repr(metric)}")
    return 2, np.ascontiguousarray(w)


def _free_joints(robot, free, free_samples):
    """[(index, name, values (K,))] of the free-joint request, checked."""
    if free is None:
        if free_samples is not None:
            raise SolverInputError("free_samples: given without free (name the joint to sweep: "
                                   "free={'joint': None})")
        return []
    if not isinstance(free, dict) or len(free) != 1:
        raise SolverInputError(f"free: expected a dict {{joint name: value}} of one joint, found {short_repr(free)}")
    (name, value), = free.items()
    if name not in robot.joint_names:
        raise SolverInputError(f"free: unknown joint {short_repr(name)}; the joints are {', '.join(robot.joint_names)}")
    j = robot.joint_names.index(name)
    lo, hi = (-math.pi, math.pi) if robot.continuous[j] else (robot.lower[j], robot.upper[j])
    if free_samples is not None:
        if isinstance(free_samples, bool) or not isinstance(free_samples, (int, np.integer)) or not (
                1 <= free_samples <= 10_000):
            raise SolverInputError(f"free_samples: expected an integer from 1 to 10000, found {short_repr(free_samples)}")
        if robot.continuous[j]:
            values = lo + (hi - lo) * np.arange(free_samples) / free_samples
        else:
            values = np.linspace(lo, hi, int(free_samples)) if free_samples > 1 else np.array([0.5 * (lo + hi)])
        return [(j, name, values)]
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if not math.isfinite(v) or (not robot.continuous[j] and not (lo <= v <= hi)):
        raise SolverInputError(f"free: {name} = {short_repr(value)} is not a finite value within its limits "
                               f"[{lo:.6g}, {hi:.6g}]")
    return [(j, name, np.array([v]))]


class _Buffers:
    """The arrays of one all_into call, views of one block (all_solutions_core's all_at layout, so
    all_at takes the block's address); a robot keeps a pool of them: one per call in flight."""

    __slots__ = ("at", "base", "base_meta", "base_rows", "block", "meta", "packed", "q_out", "raw_exact", "raw_q",
                 "rows", "summary", "ws")

    def __init__(self, robot, base_rows, rows):
        n, ws_size = robot.dof, robot.module.WORKSPACE_SIZE
        self.base_rows, self.rows = base_rows, rows
        self.block = np.empty(layout.all_buffers_size(ws_size, n, base_rows, rows))
        self.at = self.block.ctypes.data
        (self.ws, self.raw_q, self.raw_exact, self.base, self.base_meta, self.q_out, self.meta,
         self.summary, self.packed) = layout.all_buffer_views(self.block, ws_size, n, base_rows, rows)


def _take(robot, base_rows, rows):
    pool = robot.__dict__.setdefault("_all_buffers", [])
    try:
        b = pool.pop()
    except IndexError:
        return _Buffers(robot, base_rows, rows)
    if b.base_rows < base_rows or b.rows < rows:
        return _Buffers(robot, max(base_rows, b.base_rows), max(rows, b.rows))
    return b


_POOL_SIZE = 8  # buffers a robot keeps (more calls at once make their own)


def _give(robot, b):
    pool = robot.__dict__["_all_buffers"]
    if len(pool) < _POOL_SIZE:
        pool.append(b)


class _Request:
    """A checked ik_all request, packed for all_into."""

    __slots__ = ("target", "q0", "params", "params_full", "ip_each", "ip_full", "aparams", "metric_w", "tol")


def _recall(memo, options, attempts, distinct_tol, turns, metric, changes):
    """(key, value) of a request's settings in a per-robot memo: key None when they cannot be a
    key (an unhashable value, e.g. weights as a list, or metric weights), value None when not
    remembered. The key holds each value's type: True == 1, but attempts=True is refused."""
    if not (isinstance(metric, str) and (options is None or isinstance(options, IKOptions))):
        return None, None
    key = (options, type(attempts), attempts, type(distinct_tol), distinct_tol, type(turns), turns, metric,
           *keyword_items(changes))
    try:
        return key, memo.get(key)
    except TypeError:
        return None, None


def _remember(memo, key, value):
    """memo[key] = value (nothing when key is None), the memo emptied once it holds 256."""
    if key is not None:
        if len(memo) >= 256:
            memo.clear()
        memo[key] = value


def _settings(robot, attempts, distinct_tol, turns, metric, options, changes):
    """(each Solver, full Solver, metric code, metric weights, aparams template, tol) of a
    request's settings, checked; memoised per robot for hashable ones (a control loop asks the
    same every time). The key holds each value's type: True == 1, but attempts=True is refused."""
    memo = robot.__dict__.setdefault("_all_settings", {})
    key, hit = _recall(memo, options, attempts, distinct_tol, turns, metric, changes)
    if hit is not None:
        return hit
    attempts, distinct_tol = check_attempts(attempts), check_distinct_tol(distinct_tol)
    if not isinstance(turns, (bool, np.bool_)):
        raise SolverInputError(f"turns: expected True or False, found {short_repr(turns)}")
    given = merged(options, changes, "ik_all", ALL_OPTIONS)
    each = robot._solver_of(_each_options(given))
    full = robot._solver_of(_full_options(given))
    code, metric_w = _metric(robot, metric)
    aparams = np.array([attempts, distinct_tol, float(bool(turns)), 0.0, code,
                        float(robot.module.CLOSED_FORM is not None), 0.0, 0.0])
    value = (each, full, code, metric_w, aparams, given.tol)
    _remember(memo, key, value)
    return value


def _pack(robot, target, q0, attempts, distinct_tol, turns, metric, options, changes):
    each, full, code, metric_w, aparams, tol = _settings(robot, attempts, distinct_tol, turns, metric, options,
                                                         changes)
    r = _Request()
    r.target, r.params = robot._with_target(each.params, target)
    if r.params is each.params:
        r.params_full = full.params
    else:  # the mask of a position-only target
        r.params_full = full.params.copy()
        r.params_full[4:] = r.params[4:]
    r.ip_each, r.ip_full = each.iparams, full.iparams
    r.metric_w = metric_w
    have_q0 = q0 is not None
    r.q0 = start_array(robot, q0) if have_q0 else robot.default_q0
    r.aparams = aparams.copy()
    r.aparams[3] = float(have_q0)
    r.tol = tol
    return r


def _read_only(values):
    """A read-only copy: numba then types it as the module's own limit arrays are typed, so the
    locked solve reuses the robot's compiled loop instead of compiling a second one."""
    copy = values.copy()
    copy.flags.writeable = False
    return copy


def _call(robot, r, lower, upper, continuous, q0, locked=False, entry=None, extra=()):
    """One all_into (locked: all_locked_into; or ``entry`` with the ``extra`` arguments after the
    usual ones) call: (q (k, n), meta (k, 8), summary (6,))."""
    if entry is None:
        entry = robot.module.all_locked_into if locked else robot.module.all_into
    base_rows = max(int(r.aparams[0]), CLOSED_FORM_MAX_ANSWERS) + 1
    rows = base_rows
    while True:
        b = _take(robot, base_rows, rows)
        try:
            count = entry(r.target, q0, lower, upper, continuous, r.params, r.params_full, r.ip_each, r.ip_full,
                          r.aparams, r.metric_w, b.ws, robot._no_history, b.raw_q, b.raw_exact, b.base, b.base_meta,
                          b.q_out, b.meta, b.summary, *extra)
            if count <= b.rows:
                return b.q_out[:max(count, 0)].copy(), b.meta[:max(count, 0)].copy(), b.summary[:6].copy()
            rows = count
        finally:
            _give(robot, b)


def _merged_sets(robot, parts, have_q0, q0, metric, metric_w):
    """One (q, meta) from the sets of several free-joint values, re-sorted."""
    q = np.concatenate([p[0] for p in parts]) if parts else np.empty((0, robot.dof))
    meta = np.concatenate([p[1] for p in parts]) if parts else np.empty((0, 8))
    if len(q) == 0:
        return q, meta
    if have_q0:
        d = np.where(robot.continuous, wrap_angles(q - q0), q - q0)
        meta[:, 0] = (np.sqrt((d * d).sum(1)) if metric == 1 else (np.abs(d) * metric_w).max(1) if metric == 2
                      else np.abs(d).max(1))
    order = np.lexsort(tuple(np.round(q[:, i], 9) for i in reversed(range(robot.dof))) + (meta[:, 0],))
    return q[order], meta[order]


def _filtered(robot, q, meta, accept):
    if accept is None:
        return q, meta
    if not callable(accept):
        raise SolverInputError(f"accept: expected a callable fn(q) -> bool, found {short_repr(accept)}")
    keep = np.zeros(len(q), dtype=bool)
    for k in range(len(q)):
        try:
            keep[k] = bool(accept(q[k].copy()))
        except Exception as exc:  # a user callback: its error is reported once, as bad input
            raise SolverInputError(f"accept: raised {type(exc).__name__}: {exc} on answer {k}, "
                                   f"q = {np.array2string(q[k], precision=6, separator=', ')}") from None
    return q[keep], meta[keep]


_ndarray = np.ndarray
_F64 = np.dtype(np.float64)
_VECTOR_STRIDES = (8,)
_UNSET = object()
_COUNT_MASK = (1 << layout.ALL_COUNT_BITS) - 1  # all_at's return value: the count, then the flags
_PACKED_TAIL = layout.ALL_TARGET_ROOM
_FREE_KEEP = (1 << layout.ALL_CANDIDATES_SHIFT) - 1  # a free-joint call's code without its candidates


class _Source:
    """What a packed AllSolutions reads from the settings that made it: dof, the method's name when
    the closed form gave the candidates and when it did not (other), whether that closed form is
    exact (lists every branch), its branch function and geometry (None: none)."""

    __slots__ = ("dof", "method", "other", "exact", "label", "geometry")

    def __init__(self, dof, method, other, exact, label, geometry):
        self.dof, self.method, self.other, self.exact = dof, method, other, exact
        self.label, self.geometry = label, geometry


def _free_source(robot, name, family):
    """The _Source of ik_all(free={name: v}) results, made once per robot and joint (no branch
    labels; every free-joint family is exact, and the call clears the complete flag where the
    family does not hold at v)."""
    sources = robot.__dict__.setdefault("_free_sources", {})
    source = sources.get(name)
    if source is None:
        source = sources[name] = _Source(robot.dof, f"free_joint:{name}:closed_form:{family}", f"free_joint:{name}",
                                         True, None, None)
    return source


class AllSolver:
    """``robot.ik_all`` with its settings bound: ``robot.all_solver(attempts, metric=..., turns=...,
    accept=..., distinct_tol=..., options=..., **changes)`` checks and packs them once.

    ``solver(target, q0=None)`` is ``robot.ik_all(target, q0=q0, <the bound settings>)``: the same
    AllSolutions (same answers, same order, same flags). ``solver.into(target, q0, q_out)`` writes
    the answers into q_out (a writeable C-contiguous float64 (k_max, n) array), nearest q0 first,
    and returns their number k: when k > k_max only the first k_max are written (call again with
    a larger q_out); nothing else is allocated. For a full-pose target as a C-contiguous float64
    (4, 4) array (and q0 None or a C-contiguous float64 (n,)) a call is one compiled call
    (``all_at``) with ints for every other array; any other target or q0 takes ``ik_all``'s
    checked path. Bad input raises ``ik_all``'s SolverInputError. Safe to call from several
    threads at once (buffers from the robot's pool). A free joint is ``ik_all``'s alone::

        solver = robot.all_solver(metric="l2")
        out = np.empty((8, robot.dof))
        k = solver.into(T, q_now, out)      # out[:k]: every answer, nearest q_now first
    """

    __slots__ = ("_accept", "_at_none", "_at_q0", "_base_rows", "_blocks", "_cont_at", "_entry", "_fast",
                 "_free_fast", "_ip_at", "_keywords", "_n", "_no_dest", "_pool", "_q0", "_q_width", "_source",
                 "_tail", "_target_strides", "robot")

    def __init__(self, robot, attempts=64, *, metric="max", turns=False, accept=None, distinct_tol=1e-6,
                 options=None, **changes):
        each, full, _code, metric_w, aparams, _tol = _settings(robot, attempts, distinct_tol, turns, metric,
                                                               options, changes)
        if accept is not None and not callable(accept):
            raise SolverInputError(f"accept: expected a callable fn(q) -> bool, found {short_repr(accept)}")
        self.robot = robot
        self._keywords = dict(changes, attempts=attempts, metric=metric, turns=turns, distinct_tol=distinct_tol,
                              options=options)
        self._accept = accept
        module = robot.module
        m = robot.task_dim
        self._fast = False  # a module with all_at, options that pack as all_at reads them
        self._entry = self._first_entry
        self._at_none = self._at_q0 = None
        self._pool = robot.__dict__.setdefault("_all_buffers", [])
        lengths_ok = all(a.shape == (4 + m,) for a in (each.params, full.params)) and all(
            a.shape == (layout.ALL_AT_IPARAMS,) for a in (each.iparams, full.iparams))
        if hasattr(module, "all_at") and getattr(module, "_UNCHECKED", None) is None and lengths_ok:
            blocks = []
            for have_q0 in (0.0, 1.0):
                a = aparams.copy()
                a[3] = have_q0
                blocks.append(np.ascontiguousarray(np.concatenate(
                    [robot.lower, robot.upper, each.params, full.params, a, metric_w]), dtype=np.float64))
            ints = np.ascontiguousarray(np.concatenate([each.iparams, full.iparams]), dtype=np.int64)
            continuous = np.ascontiguousarray(robot.continuous, dtype=np.bool_)
            self._blocks = (blocks, ints, continuous)  # all_at reads them by address: kept alive here
            self._at_none, self._at_q0 = blocks[0].ctypes.data, blocks[1].ctypes.data
            self._ip_at, self._cont_at = ints.ctypes.data, continuous.ctypes.data
            # the compiled entry point of all_at for a C-contiguous float64 target and q0 and ints (all a
            # fast call passes), found by the robot's first fast call (_first_entry)
            self._entry = robot.__dict__.get("_all_at_entry", self._first_entry)
            self._fast = True
        self._base_rows = max(int(aparams[0]), CLOSED_FORM_MAX_ANSWERS) + 1
        self._target_strides = (32, 8) if robot.task == "pose" else _VECTOR_STRIDES
        self._q0 = robot.default_q0
        self._q_width = (robot.dof,)
        self._no_dest = np.empty((0, robot.dof))  # all_at's dest when nothing is copied
        self._free_fast = self._fast and hasattr(module, "all_free_at")
        # the packed result (finish_at) as rows of n: k answers, then 8 k meta entries and the target
        self._n, self._tail = robot.dof, _PACKED_TAIL + robot.dof - 1
        form = module.CLOSED_FORM
        # an exact family lists every branch; a search family's roots may miss one
        self._source = _Source(robot.dof, f"closed_form:{form}", "sampling",
                               str(getattr(module, "CLOSED_FORM_METHOD", "")).startswith("exact"),
                               BRANCH_FUNCTIONS.get(form), getattr(module, "CLOSED_FORM_GEOMETRY", None))

    def __repr__(self):
        return f"<ikgen AllSolver of {self.robot.name!r}: {self._keywords!r}>"

    def _first_entry(self, *args):
        """The first fast call: numba's dispatcher (compiles or loads all_at), then its compiled
        entry point for these types, for this solver and the robot's later ones."""
        dispatcher = self.robot.module.all_at
        count = dispatcher(*args)
        self._entry = _entry_point(self.robot, dispatcher, args, "_all_at_entry")
        return count

    def _first_free_entry(self, *args):
        """The robot's first fast free-joint call: numba's dispatcher (all_free_at), then its
        compiled entry point."""
        dispatcher = self.robot.module.all_free_at
        count = dispatcher(*args)
        _entry_point(self.robot, dispatcher, args, "_all_free_at_entry")
        return count

    def _run(self, target, q0, dest=None, free=None):
        """(buffers, code) of one all_at call (all_free_at with the free-joint buffer ``free``), code
        its return value (the count in the low bits, then the flags: layout.ALL_COUNT_BITS ...), or
        None when the request needs ik_all's checked path (a target of another size, not a proper
        pose, q0 not finite or outside the limits). The caller reads the buffers, then gives them
        back to the pool. dest: a C-contiguous float64 (k, n) array the first k answers are copied
        into as well (None: no copy)."""
        if dest is None:
            dest = self._no_dest
        pool = self._pool
        try:
            b = pool.pop()
        except IndexError:
            b = _Buffers(self.robot, self._base_rows, self._base_rows)
        if q0 is None:
            at, q0 = self._at_none, self._q0
        else:
            at = self._at_q0
        try:
            while True:
                if free is None:
                    code = self._entry(target, q0, dest, at, self._ip_at, self._cont_at, b.at, b.base_rows, b.rows)
                else:
                    entry = self.robot.__dict__.get("_all_free_at_entry") or self._first_free_entry
                    code = entry(target, q0, dest, free, at, self._ip_at, self._cont_at, b.at, b.base_rows, b.rows)
                count = code & _COUNT_MASK
                if code < 0 or count <= b.rows:
                    break
                b = _Buffers(self.robot, b.base_rows, count)  # more answers than rows (turns=True): room for them
        except ValueError:  # an array of the wrong size (a (k, 4) target): the checked path says which
            pool.append(b)
            return None
        except ZeroDivisionError:
            pool.append(b)
            raise divides_by_zero() from None
        if code < 0:
            pool.append(b)
            return None
        return b, code

    def _solve(self, target, q0, accept):
        if (self._fast and type(target) is _ndarray and target.dtype is _F64 and target.strides == self._target_strides
                and (q0 is None or (type(q0) is _ndarray and q0.dtype is _F64 and q0.strides == _VECTOR_STRIDES))):
            out = self._run(target, q0)
            if out is not None:
                code = out[1]
                found = AllSolutions.packed(self._packed_copy(*out), code, self._source)
                if accept is None:
                    return found
                q, meta = _filtered(self.robot, found.q, found._meta, accept)
                source = self._source
                branches = None
                if source.label is not None and code & layout.ALL_CLOSED_FORM:
                    branches = (source.label, source.geometry, target.copy())
                return AllSolutions(q, meta, found.complete, found.singular, found.method, branches, found.candidates)
        return _checked(self.robot, target, q0, accept, self._keywords)

    def _solve_free(self, target, q0, accept, free):
        """ik_all(target, q0, free={name: v}) in one all_free_at call: a C-contiguous float64 pose, q0
        None or a float64 (n,) array, one joint of the module's FREE_JOINTS at a finite float or int
        value within its limits. None for anything else (ik_all's checked path, which says what is
        wrong), or when the compiled call finds q0 not within the limits."""
        robot = self.robot
        if not (self._free_fast and type(free) is dict and len(free) == 1 and type(target) is _ndarray
                and target.dtype is _F64 and target.strides == self._target_strides
                and (q0 is None or (type(q0) is _ndarray and q0.dtype is _F64 and q0.strides == _VECTOR_STRIDES))):
            return None
        (name, value), = free.items()
        joint = lockable(robot).get(name) if type(name) is str else None
        if joint is None or type(value) not in (float, int):
            return None
        k, family = joint
        v = float(value)
        if not robot.lower[k] <= v <= robot.upper[k]:  # (NaN fails too)
            return None
        buf = take_buffer(robot, k, v)
        try:
            out = self._run(target, q0, free=buf)
            holds = buf[2] == 1.0
        finally:
            give_buffer(robot, buf)
        if out is None:
            return None
        packed, code = self._packed_copy(*out), out[1]
        # complete only where the family holds at v; no candidate count (as the checked path)
        code &= _FREE_KEEP if holds else _FREE_KEEP & ~layout.ALL_COMPLETE
        found = AllSolutions.packed(packed, code, _free_source(robot, name, family))
        if accept is None:
            return found
        q, meta = _filtered(robot, found.q, found._meta, accept)
        return AllSolutions(q, meta, complete=found.complete, singular=found.singular, method=found.method)

    def _packed_copy(self, b, code):
        """The rows of n of b's packed result that hold one call's answers, meta rows and target
        (all_solutions_core.finish_at; the answers are the first k rows), copied; b goes back to
        the pool."""
        k = code & _COUNT_MASK
        packed = b.packed[:k + (8 * k + self._tail) // self._n].copy()
        pool = self._pool
        if len(pool) < _POOL_SIZE:
            pool.append(b)
        return packed

    def solve(self, target, q0=None) -> AllSolutions:
        """robot.ik_all(target, q0=q0) with the bound settings (see the class docstring)."""
        return self._solve(target, q0, self._accept)

    __call__ = solve

    def into(self, target, q0, q_out) -> int:
        """Every answer into q_out (k_max, n), nearest q0 first; their number (see the class docstring)."""
        if not (type(q_out) is _ndarray and q_out.dtype is _F64 and q_out.ndim == 2
                and q_out.shape[1] == self._q_width[0] and q_out.flags.carray):
            raise SolverInputError(f"q_out: expected a writeable C-contiguous float64 array of shape (k_max, "
                                   f"{self._q_width[0]}), found {describe_array(q_out)}")
        if (self._fast and self._accept is None and type(target) is _ndarray and target.dtype is _F64
                and target.strides == self._target_strides
                and (q0 is None or (type(q0) is _ndarray and q0.dtype is _F64 and q0.strides == _VECTOR_STRIDES))):
            out = self._run(target, q0, q_out)  # the answers are copied into q_out in the compiled call
            if out is not None:
                b, code = out
                _give(self.robot, b)
                return code & _COUNT_MASK
        q = self.solve(target, q0).q
        count = q.shape[0]
        w = min(count, q_out.shape[0])
        q_out[:w] = q[:w]
        return count


def _entry_point(robot, dispatcher, args, attr):
    """The compiled entry point of ``dispatcher`` (all_at, all_free_at) for these argument types
    (after a call with them), remembered on the robot as ``attr``; the dispatcher itself when numba
    has none (NUMBA_DISABLE_JIT)."""
    entry = compiled_entry(dispatcher, args)
    if entry is None:
        return dispatcher
    setattr(robot, attr, entry)
    return entry


def _checked(robot, target, q0, accept, keywords):
    """ik_all's checked path with a solver's keywords."""
    kw = dict(keywords)
    attempts = kw.pop("attempts")
    return checked_ik_all(robot, target, attempts, q0=q0, accept=accept, **kw)


def bound_solver(robot, attempts, distinct_tol, turns, metric, options, changes):
    """The AllSolver of these settings: the last one by identity of every value (a control loop
    asks the same each time, and a literal is the same object each call), else the memo's."""
    last = robot.__dict__.get("_all_last")
    if (last is not None and last[0] is attempts and last[1] is distinct_tol and last[2] is turns
            and last[3] is metric and last[4] is options and len(last[5]) == len(changes)):
        same = True
        for name, value in changes.items():
            if last[5].get(name, _UNSET) is not value:
                same = False
                break
        if same:
            return last[6]
    memo = robot.__dict__.setdefault("_all_solvers", {})
    key, solver = _recall(memo, options, attempts, distinct_tol, turns, metric, changes)
    if solver is None:
        solver = AllSolver(robot, attempts, metric=metric, turns=turns, distinct_tol=distinct_tol, options=options,
                           **changes)
        _remember(memo, key, solver)
    if key is not None:  # remembered by identity only when its values are hashable (immutable)
        robot._all_last = (attempts, distinct_tol, turns, metric, options, dict(changes), solver)
    return solver


@refusing_division_by_zero
def checked_ik_all(robot, target, attempts=64, *, q0=None, metric="max", turns=False, accept=None, free=None,
                   free_samples=None, distinct_tol=1e-6, options=None, **changes) -> AllSolutions:
    """ik_all with every input converted and checked in Python (any target form, a free joint)."""
    if not hasattr(robot.module, "all_into") or getattr(robot.module, "_UNCHECKED", None) is not None:
        return sampled_in_python(robot, target, attempts, q0=q0, metric=metric, turns=turns, accept=accept,
                                 free=free, free_samples=free_samples, distinct_tol=distinct_tol, options=options,
                                 **changes)
    r = _pack(robot, target, q0, attempts, distinct_tol, turns, metric, options, changes)
    frees = _free_joints(robot, free, free_samples)
    code = int(r.aparams[4])
    if not frees:
        q, meta, summary = _call(robot, r, robot.lower, robot.upper, robot.continuous, r.q0)
        if summary[0] == -1.0 and summary[1] == -1.0:  # the module's own target check: let ik say why
            robot.ik(target, options=options, **changes)
        form = robot.module.CLOSED_FORM
        method = f"closed_form:{form}" if summary[5] == 1.0 else "sampling"
        q, meta = _filtered(robot, q, meta, accept)
        label = BRANCH_FUNCTIONS.get(form) if summary[5] == 1.0 else None
        branches = None if label is None else (label, robot.module.CLOSED_FORM_GEOMETRY, np.array(r.target))
        # an exact family lists every branch; a search family's roots may miss one
        complete = summary[0] == 1.0 and str(getattr(robot.module, "CLOSED_FORM_METHOD", "")).startswith("exact")
        return AllSolutions(q, meta, complete=bool(complete), singular=bool(summary[1] == 1.0),
                            method=method, branches=branches, candidates=int(summary[2]))
    (j, name, values), = frees
    # the module's closed form is of the whole arm; the locked chain may have its own (free_solutions)
    family = free_family(robot, j)
    r.aparams[5] = 0.0 if family is None else 1.0
    lower, upper, continuous = robot.lower.copy(), robot.upper.copy(), robot.continuous.copy()
    continuous[j] = False
    parts, singular, complete, used = [], False, family is not None and len(values) == 1, False
    for v in values:
        lower[j] = upper[j] = v
        start = r.q0.copy()
        start[j] = v
        limits = (_read_only(lower), _read_only(upper), _read_only(continuous))
        if family is None:
            q, meta, summary = _call(robot, r, *limits, start, locked=True)
        else:  # complete: every branch of an exact family listed, none singular, the family holds at v
            q, meta, summary, holds = call_free(robot, _call, r, *limits, start, j, float(v))
            complete = complete and holds and summary[0] == 1.0
            used = used or summary[5] == 1.0  # not for a position-only target: sampled starts
        parts.append((q, meta))
        singular = singular or summary[1] == 1.0
    # one value: the compiled call sorted its set already; several: the union, sorted again
    q, meta = parts[0] if len(parts) == 1 else _merged_sets(robot, parts, q0 is not None, r.q0, code, r.metric_w)
    q, meta = _filtered(robot, q, meta, accept)
    method = f"free_joint:{name}" + (f":closed_form:{family}" if used else "")
    return AllSolutions(q, meta, complete=bool(complete), singular=bool(singular), method=method)


def sampled_in_python(robot, target, attempts=64, *, q0=None, metric="max", turns=False, accept=None, free=None,
                      free_samples=None, distinct_tol=1e-6, options=None, **changes) -> AllSolutions:
    """ik_all for a module without ``all_into`` (a compiled twin): the sampled starts one
    compiled solve each, confirmed and de-duplicated in numpy. Turns are not expanded and no
    joint can be free here."""
    if free is not None or free_samples is not None or turns:
        raise SolverInputError("ik_all: free, free_samples and turns need the jitted module (this robot runs on "
                               "a compiled twin); load it with ikgen.load(..., compiled=False)")
    r = _pack(robot, target, q0, attempts, distinct_tol, False, metric, options, changes)
    rng = seed_rng(int(r.ip_each[3]))
    count = int(r.aparams[0])
    starts = np.array([robot.random_q(rng) for _ in range(count)])
    revolute = np.array([t == "revolute" for t in robot.module.JOINT_TYPES])
    same_tol = max(r.aparams[1], 10 * r.tol)
    ws = np.empty(robot.module.WORKSPACE_SIZE)
    info = ws[:8]
    qs, metas = [], []
    answer = np.empty(robot.dof)
    for i in range(count):
        robot._solve_into(r.target, starts[i], r.params, r.ip_each, answer, ws, robot._no_history)
        if info[0] != 0.0 or not robot.within_limits(answer):
            continue
        if any(np.all(np.abs(np.where(revolute, wrap_angles(answer - o), answer - o)) <= same_tol) for o in qs):
            continue
        qs.append(answer.copy())
        metas.append([0.0, info[3], 0.0, info[1], 0.0, len(metas), info[4], info[5]])
    if not qs:
        robot._solve_into(r.target, r.q0, r.params_full, r.ip_full, answer, ws, robot._no_history)
        if info[0] == 0.0:
            qs.append(answer.copy())
            metas.append([0.0, info[3], 0.0, info[1], 0.0, 0.0, info[4], info[5]])
    q = np.array(qs).reshape(len(qs), robot.dof)
    meta = np.array(metas, dtype=np.float64).reshape(len(qs), 8)
    q, meta = _merged_sets(robot, [(q, meta)], q0 is not None, r.q0, int(r.aparams[4]), r.metric_w)
    q, meta = _filtered(robot, q, meta, accept)
    return AllSolutions(q, meta, complete=False, singular=False, method="sampling")

