"""``Robot.ik_all``: every answer of one target, in one compiled call (``all_solutions_core``).

The Python side checks the request, packs it, takes a set of buffers from the robot's pool,
calls the generated module's ``all_into`` once (per value of a free joint) and builds one
:class:`~ikgen.runtime.results.AllSolutions` from the arrays it wrote. An ``accept`` filter
then runs in Python on each answer. A robot on a compiled twin (no numba) runs the same method
with its ``solve_into`` start by start (``sampled_in_python``).

No numba here: the compiled call is the module's.
"""
from __future__ import annotations

import math

import numpy as np

from ikgen._text import short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime.angles import wrap_angles
from ikgen.runtime.branches import BRANCH_FUNCTIONS
from ikgen.runtime.free_solutions import call_free, free_family
from ikgen.runtime import layout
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
    """The arrays of one all_into call (a robot keeps a pool of them: one per call in flight)."""

    __slots__ = ("rows", "ws", "raw_q", "raw_exact", "base", "base_meta", "q_out", "meta", "summary")

    def __init__(self, robot, base_rows, rows):
        n = robot.dof
        self.rows = rows
        self.ws = np.empty(robot.module.WORKSPACE_SIZE)
        self.raw_q = np.empty((CLOSED_FORM_MAX_ANSWERS, n))
        self.raw_exact = np.empty(CLOSED_FORM_MAX_ANSWERS)
        self.base = np.empty((base_rows, n))
        self.base_meta = np.empty((base_rows, 8))
        self.q_out = np.empty((rows, n))
        self.meta = np.empty((rows, 8))
        self.summary = np.empty(_SUMMARY_EXTRA + 2 * n + max(n * n, 3 * n, 8))


def _take(robot, base_rows, rows):
    pool = robot.__dict__.setdefault("_all_buffers", [])
    try:
        b = pool.pop()
    except IndexError:
        return _Buffers(robot, base_rows, rows)
    if b.base.shape[0] < base_rows or b.rows < rows:
        return _Buffers(robot, max(base_rows, b.base.shape[0]), max(rows, b.rows))
    return b


def _give(robot, b):
    pool = robot.__dict__["_all_buffers"]
    if len(pool) < 8:
        pool.append(b)


class _Request:
    """A checked ik_all request, packed for all_into."""

    __slots__ = ("target", "q0", "params", "params_full", "ip_each", "ip_full", "aparams", "metric_w", "tol")


def _settings(robot, attempts, distinct_tol, turns, metric, options, changes):
    """(each Solver, full Solver, metric code, metric weights, aparams template, tol) of a
    request's settings, checked; memoised per robot for hashable ones (a control loop asks the
    same every time). The key holds each value's type: True == 1, but attempts=True is refused."""
    memo = robot.__dict__.setdefault("_all_settings", {})
    key = None
    if isinstance(metric, str) and (options is None or isinstance(options, IKOptions)):
        key = (options, type(attempts), attempts, type(distinct_tol), distinct_tol, type(turns), turns, metric,
               *keyword_items(changes))
        try:
            hit = memo.get(key)
        except TypeError:  # an unhashable keyword value (e.g. weights as a list)
            key = hit = None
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
    if key is not None:
        if len(memo) >= 256:
            memo.clear()
        memo[key] = value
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


def ik_all(robot, target, attempts=64, *, q0=None, metric="max", turns=False, accept=None, free=None,
           free_samples=None, distinct_tol=1e-6, options=None, **changes) -> AllSolutions:
    """See :meth:`ikgen.runtime.robot.Robot.ik_all`."""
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
        branches = None if label is None else (
            lambda q, g=robot.module.CLOSED_FORM_GEOMETRY, T=r.target: label(g, T, q))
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

