"""Solver: IK on one robot with one options object bound, the call a control loop makes.

``robot.solver(options)`` validates and packs the options once; a call then checks only what
the compiled solve relies on (array type, dtype, shape, C layout) and hands the arrays to the
compiled entry point, which returns the status code (``solve`` reads the rest of the info vector
back for its result). The generated module's ``solve_at`` takes the target, q0 and q_out as
arrays and the solver's own params, iparams and work space by address: numba unboxes an array
argument at ~100 ns (a reference-counted record, released under the GIL), an int at a few ns. Finiteness, proper poses and joint limits
are checked by the compiled solve itself (status invalid_input); only then does the Python
validation run, to say what was wrong in the same words as ``robot.ik``.

The fast check of an array is its type, dtype and strides: C-contiguous float64 strides fix
the number of dimensions and the layout, which is what the compiled entry point relies on to
read the array; the sizes are checked by the compiled call itself (solve_into refuses a wrong
size with ValueError before it reads anything), and then the Python validation says what.

Work spaces come from a per-robot pool: a call takes one (``list.pop``), solves in it, reads the
info back and returns it. A work space is never in two calls at once, whatever the threads,
signal handlers or callbacks in between, and the pool holds at most as many as ran at once.

No numba here: a robot on a compiled twin uses this module without it.
"""
from __future__ import annotations

import functools

import numpy as np

from ikgen._text import short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime import codes
from ikgen.runtime.inputs import start_array, target_array
from ikgen.runtime.results import IKResult

_ndarray = np.ndarray
_empty = np.empty
_F64 = np.dtype(np.float64)  # builtin dtypes are singletons: an identity test is the cheapest check
_INVALID = int(codes.INVALID)
_NONFINITE = int(codes.NONFINITE)
_VECTOR_STRIDES = (8,)  # a float64 vector with these strides is 1-D and C-contiguous


def compiled_entry(dispatcher, args):
    """The compiled entry point of a numba dispatcher for the types of ``args`` (after a call with
    them): calling it skips the dispatcher's type resolution. None when there is none (a plain
    function under NUMBA_DISABLE_JIT, or a signature that was not compiled)."""
    overloads = getattr(dispatcher, "overloads", None)
    if overloads is None:
        return None
    compiled = overloads.get(tuple(dispatcher.typeof_pyval(a) for a in args))
    return None if compiled is None else compiled.entry_point


class FirstCall:
    """Calls a jitted function through numba's dispatcher (which compiles it or loads it from the
    cache), then sets ``owner.<attr>`` (and ``self.entry``) to its compiled entry point, so later
    calls skip the dispatcher. Callers pass only arrays of the types of that first call
    (C-contiguous float64 / int64), which is what made the dispatcher pick that entry point."""

    __slots__ = ("owner", "attr", "dispatcher", "entry")

    def __init__(self, owner, attr, dispatcher):
        self.owner, self.attr, self.dispatcher = owner, attr, dispatcher
        self.entry = None  # set by the first call

    def __call__(self, *args):
        result = self.dispatcher(*args)
        entry = compiled_entry(self.dispatcher, args)
        self.entry = self.dispatcher if entry is None else entry
        setattr(self.owner, self.attr, self.entry)
        return result


def make_workspace(size: int, dof: int) -> tuple:
    """(ws, info, q0, ws_at): the loop's work space, its info vector (a view of ws[:8]), room for
    a copy of q0 (when q_out is q0 itself) and the address of ws's data (for solve_at)."""
    ws = np.empty(size)
    return ws, ws[:8], np.empty(dof), ws.ctypes.data


def describe_array(value) -> str:
    """What an argument that should have been an output array is, for a message."""
    if type(value) is not _ndarray:
        return short_repr(value)
    flags = value.flags
    kind = ("" if flags.writeable else "read-only ") + ("" if flags.c_contiguous else "non-contiguous ")
    return f"a {kind}{value.dtype} array of shape {value.shape}"


def check_out(value, shape, what: str):
    """Refuse an output array the compiled code cannot write in place."""
    if not (type(value) is _ndarray and value.dtype is _F64 and value.shape == shape and value.flags.c_contiguous
            and value.flags.writeable):
        raise SolverInputError(f"{what}: expected a writeable C-contiguous float64 array of shape {shape}, "
                               f"found {describe_array(value)}")


def refuse(robot, target, q0):
    """Raise the SolverInputError of a solve the compiled code reported invalid_input."""
    target_array(robot, target)
    start_array(robot, q0)
    raise SolverInputError("target or q0: not finite, not a proper pose, or outside the limits")


def divides_by_zero() -> SolverInputError:
    """The error of a solve whose FK expressions divided by zero (numba's error model raises
    ZeroDivisionError, e.g. for d/dq log(q) at q = 0): at q0 or at an iterate."""
    return SolverInputError("q0: the robot's expressions divide by zero at q0 or at an iterate of the solve "
                            "(e.g. the derivative of log(q) at q = 0); start from another q0 or keep the "
                            "expressions' domain away from the joint limits")


def refusing_division_by_zero(method):
    """``method`` with numba's ZeroDivisionError from a robot's expressions turned into the
    one-line SolverInputError of :func:`divides_by_zero` (for the batch, path and all-solutions
    calls, whose compiled calls are spread over several sites)."""
    @functools.wraps(method)
    def call(*args, **kwargs):
        try:
            return method(*args, **kwargs)
        except ZeroDivisionError:
            raise divides_by_zero() from None
    return call


class Solver:
    """IK on ``robot`` with ``options`` bound: ``robot.solver(options)`` (or with keywords,
    ``robot.solver(tol=1e-9)``). The options are validated and packed once, when it is made.

    ``solver(target, q0=None, q_out=None)`` (or ``solver.solve``) is ``robot.ik(target, q0,
    options=options)`` with the same answer bit for bit; it allocates the IKResult and its info
    list, and q unless ``q_out`` is given (the result's q is then q_out itself).
    ``solver.into(target, q0, q_out)`` writes the answer into ``q_out`` and returns the status
    code (``codes.CONVERGED``, 0, when converged; ``STATUS_NAMES[code]`` names it): no array, list
    or result is allocated. q_out: a writeable C-contiguous float64 (n,) array. It may be q0
    itself (q0 is then copied first, as the solve reads q0 while it writes q_out): two arrays
    swapped each cycle avoid that copy. It must not otherwise overlap q0 or the target.

    Both accept any target and q0 ``robot.ik`` accepts; a C-contiguous float64 target of the task's
    shape (and q0 of (n,)) goes to the compiled call as it is. Bad input raises the SolverInputError
    ``robot.ik`` raises; not converging is a status. Safe to call from several threads at once.

    A control loop::

        solver = robot.solver(IKOptions(tol=1e-9, timeout=1e-3))
        q, q_next = robot.default_q0.copy(), np.empty(robot.dof)
        while running:
            if solver.into(read_target(), q, q_next) != 0:  # the best found when not converged
                handle_miss()
            q, q_next = q_next, q
            send(q)
    """

    __slots__ = ("robot", "options", "params", "iparams", "history", "_solve", "_first", "_solve_at", "_first_at",
                 "_packed", "_params_at", "_iparams_at", "_params_size", "_iparams_size", "_pool", "_new", "_with_target", "_target_strides",
                 "_q_shape", "_dof", "_q0", "_rows", "_no_history")

    def __init__(self, robot, options, params, iparams, *, solve, solve_at=None, workspaces, new_workspace,
                 with_target, no_history):
        """Made by the robot (``robot.solver``): solve is its compiled solve_into entry point or the
        FirstCall that finds it, solve_at likewise for the module's solve_at (None: a module
        without it, and every call goes through solve_into); workspaces its pool and
        new_workspace() -> a new one; with_target(params, target) -> (target array, params)
        converts any accepted target."""
        self.robot = robot
        self.options = options
        self.params = params
        self.iparams = iparams
        self.history = options.history
        # solve_at reads params and iparams at these addresses: _packed keeps the arrays alive
        # whatever a caller does to the public attributes
        params, iparams = np.ascontiguousarray(params), np.ascontiguousarray(iparams, dtype=np.int64)
        self._packed = (params, iparams)
        self._params_at, self._iparams_at = params.ctypes.data, iparams.ctypes.data
        self._params_size, self._iparams_size = params.shape[0], iparams.shape[0]
        self._rows = int(iparams[1] + iparams[2] + 1)  # history rows: every iterate and each start
        self._pool = workspaces
        self._new = new_workspace
        self._with_target = with_target
        self._target_strides = (32, 8) if robot.task == "pose" else _VECTOR_STRIDES  # (4, 4) or (m,)
        self._q_shape = (robot.dof,)
        self._dof = robot.dof
        self._q0 = robot.default_q0
        self._no_history = no_history
        self._first = solve
        self._solve = _entry_or(solve, self._first_solve)
        self._first_at = solve_at
        self._solve_at = None if solve_at is None else _entry_or(solve_at, self._first_solve_at)

    def __repr__(self):
        return f"<ikgen Solver of {self.robot.name!r}: {self.options!r}>"

    def _first_solve(self, *args):
        first = self._first
        (first.entry or first)(*args)  # the robot's first solve finds the entry point
        self._solve = first.entry

    def _first_solve_at(self, *args):
        first = self._first_at
        status = (first.entry or first)(*args)
        self._solve_at = first.entry
        return status

    def _checked(self, target, q0, params=None):
        """(target array, q0 array, params): the arrays of any accepted target and q0, checked in
        full (the path of anything the fast checks did not pass); params: the packed values to
        start from (None: this solver's)."""
        target_arr, params = self._with_target(self.params if params is None else params, target)
        return target_arr, (self._q0 if q0 is None else start_array(self.robot, q0)), params

    def _run(self, target_arr, q0_arr, params, q_out, buffers, hist):
        """The status code of one solve in the work space ``buffers`` (the compiled call)."""
        if hist is None and self._solve_at is not None:
            if params is self.params:
                return self._solve_at(target_arr, q0_arr, q_out, self._params_at, self._params_size, self._iparams_at,
                                      self._iparams_size, buffers[3])
            params = np.ascontiguousarray(params)  # kept alive by this name through the call
            return self._solve_at(target_arr, q0_arr, q_out, params.ctypes.data, params.shape[0], self._iparams_at,
                                  self._iparams_size, buffers[3])
        ws = buffers[0]
        self._solve(target_arr, q0_arr, params, self.iparams, q_out, ws, self._no_history if hist is None else hist)
        return int(ws[0])

    def solve(self, target, q0=None, q_out=None, _params=None) -> IKResult:
        """The IKResult of solving fk(q) = target from q0 (None: robot.default_q0), q written into
        q_out when given (see the class docstring). _params (the robot's): this solver's packed
        params with other lock values written in (Robot.ik's path for a lock that changes)."""
        packed = self.params if _params is None else _params
        if (type(target) is _ndarray and target.dtype is _F64 and target.strides == self._target_strides
                and (q0 is None or (type(q0) is _ndarray and q0.dtype is _F64 and q0.strides == _VECTOR_STRIDES))):
            target_arr, q0_arr, params = target, (self._q0 if q0 is None else q0), packed
        else:
            target_arr, q0_arr, params = self._checked(target, q0, packed)
        if q_out is None:
            q_out = _empty(self._dof)
        else:
            check_out(q_out, self._q_shape, "q_out")
        pool = self._pool
        try:
            buffers = pool.pop()
        except IndexError:
            buffers = self._new()
        if q_out is q0_arr:  # in place: the solve reads q0 while it writes q_out
            q0_copy = buffers[2]
            q0_copy[...] = q0_arr
            q0 = q0_arr = q0_copy
        hist = _empty((self._rows, self._dof + 1)) if self.history else None
        solve_at = self._solve_at
        try:
            if solve_at is not None and params is self.params and hist is None:
                status = solve_at(target_arr, q0_arr, q_out, self._params_at, self._params_size, self._iparams_at,
                                  self._iparams_size, buffers[3])
            else:
                status = self._run(target_arr, q0_arr, params, q_out, buffers, hist)
        except ValueError:  # an array of the wrong size, refused before anything was read
            self._checked(target, q0)  # says which
            raise
        except ZeroDivisionError:
            raise divides_by_zero() from None
        info = buffers[1].tolist()
        if status == _INVALID:
            refuse(self.robot, target, q0)  # the work space (holding q0's copy) is dropped
        pool.append(buffers)
        # a fast-path target beyond the input bound overflows the error norms: refused as the checked path does
        if status == _NONFINITE and target_arr is target:
            target_array(self.robot, target)
        if hist is not None:
            k = int(info[6])
            return IKResult(q_out, info, hist[:k, :self._dof].copy(), hist[:k, self._dof].copy())
        return IKResult(q_out, info)

    __call__ = solve

    def into(self, target, q0, q_out) -> int:
        """Solve fk(q) = target from q0 (None: robot.default_q0) into q_out; the status code (see
        the class docstring). History is not recorded here: history=True options are refused."""
        if self.history:
            raise SolverInputError("history: into() returns only a status; use robot.ik or solver(...) "
                                   "for the iterates")
        if (type(target) is _ndarray and target.dtype is _F64 and target.strides == self._target_strides
                and (q0 is None or (type(q0) is _ndarray and q0.dtype is _F64 and q0.strides == _VECTOR_STRIDES))):
            target_arr, q0_arr, params = target, (self._q0 if q0 is None else q0), self.params
        else:
            target_arr, q0_arr, params = self._checked(target, q0)
        if not (type(q_out) is _ndarray and q_out.dtype is _F64 and q_out.strides == _VECTOR_STRIDES
                and q_out.flags.writeable):
            check_out(q_out, self._q_shape, "q_out")
        pool = self._pool
        try:
            buffers = pool.pop()
        except IndexError:
            buffers = self._new()
        if q_out is q0_arr:  # in place: the solve reads q0 while it writes q_out
            q0_copy = buffers[2]
            q0_copy[...] = q0_arr
            q0 = q0_arr = q0_copy
        solve_at = self._solve_at
        try:
            if solve_at is not None and params is self.params:
                status = solve_at(target_arr, q0_arr, q_out, self._params_at, self._params_size, self._iparams_at,
                                  self._iparams_size, buffers[3])
            else:
                status = self._run(target_arr, q0_arr, params, q_out, buffers, None)
        except ValueError:  # an array of the wrong size, refused before anything was read
            check_out(q_out, self._q_shape, "q_out")  # says which
            self._checked(target, q0)
            raise
        except ZeroDivisionError:
            raise divides_by_zero() from None
        if status == 0:
            pool.append(buffers)
            return 0
        if status == _INVALID:
            refuse(self.robot, target, q0)  # the work space (holding q0's copy) is dropped
        pool.append(buffers)
        if status == _NONFINITE and target_arr is target:  # as in solve: refused as the checked path does
            target_array(self.robot, target)
        return status


def _entry_or(solve, first):
    """The compiled entry point behind ``solve`` (a FirstCall that has found it, or a function),
    or ``first`` (a method that makes the first call through the FirstCall)."""
    if isinstance(solve, FirstCall):
        return first if solve.entry is None else solve.entry
    return solve
