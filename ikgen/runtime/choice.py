"""Which answer a solve returns: the answer-choice options of IKOptions (rest, rest_weight,
limit_margin, locked, max_step, secondary_evals) checked against a robot and packed for the
jitted loop, and the accept hook of ``Robot.ik``.

The loop reads these values from params[4 + m:] and iparams[7:9] (see ``ikgen.runtime.loop``);
the bits of iparams[7] are ``codes.SEC_*``. Options without any of them pack exactly as before
(params of 4 + m entries, iparams of 7), so their answers are unchanged bit for bit.

The accept hook runs in Python between jitted solves: each rejected answer costs one more solve
that rejects the answers refused so far (iparams[8]) and continues with the next start, so the
k-th answer costs the solves up to it again (the starts are reproducible: the same seed gives
the same sequence of answers).

Plain Python and numpy (no numba): a robot on a compiled twin uses it without numba.
"""
from __future__ import annotations

import numpy as np

from ikgen._text import clip, short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime import codes
from ikgen.runtime.bound import make_workspace, refuse
from ikgen.runtime.inputs import start_array
from ikgen.runtime.results import IKResult

_CONVERGED = float(codes.CONVERGED)
_INVALID = float(codes.INVALID)


def _format_q(q) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in q) + "]"


def check_rest(robot, rest) -> np.ndarray:
    """The rest posture as an (n,) float array: one finite value per joint, within the limits of
    the joints that have them."""
    values = np.asarray(rest, dtype=np.float64)
    if values.shape != (robot.dof,):
        raise SolverInputError(f"rest: expected {robot.dof} joint values ({', '.join(robot.joint_names)}), "
                               f"found {len(rest)}")
    outside = [name for name, v, lo, hi, c in zip(robot.joint_names, values, robot.lower, robot.upper,
                                                  robot.continuous) if not c and not lo <= v <= hi]
    if outside:
        i = robot.joint_names.index(outside[0])
        raise SolverInputError(f"rest: {outside[0]} = {values[i]:.6g} is outside its limits "
                               f"[{robot.lower[i]:.6g}, {robot.upper[i]:.6g}]; give a posture within the limits")
    return values


def check_locked(robot, locked) -> tuple[np.ndarray, np.ndarray]:
    """(lock mask, lock values), each (n,): the named joints fixed at their values, which must be
    within the joint's limits."""
    mask, values = np.zeros(robot.dof), np.zeros(robot.dof)
    for name, value in locked:
        if name not in robot.joint_names:
            raise SolverInputError(f"locked: {clip(repr(name), 60)} is not a joint of '{robot.name}'; "
                                   f"joints: {', '.join(robot.joint_names)}")
        i = robot.joint_names.index(name)
        if not robot.continuous[i] and not robot.lower[i] <= value <= robot.upper[i]:
            raise SolverInputError(f"locked: {name} = {value:.6g} is outside its limits "
                                   f"[{robot.lower[i]:.6g}, {robot.upper[i]:.6g}]")
        mask[i], values[i] = 1.0, value
    return mask, values


def choice_flags(options) -> int:
    """The codes.SEC_* bits the options ask for (0: none)."""
    return ((codes.SEC_REST if options.rest is not None else 0)
            | (codes.SEC_MARGIN if options.limit_margin else 0)
            | (codes.SEC_LOCKED if options.locked else 0)
            | (codes.SEC_MAX_STEP if options.max_step is not None else 0))


def choice_values(options, robot) -> np.ndarray:
    """params[4 + m:] of options with answer-choice requests: rest (n), lock mask (n), lock
    values (n), rest weight, margin weight, max move (0: none), refinement evaluations."""
    if robot is None:
        raise SolverInputError("rest / locked / max_step / limit_margin: packed for a robot only "
                               "(robot.packed_options)")
    n = robot.dof
    rest = check_rest(robot, options.rest) if options.rest is not None else np.zeros(n)
    mask, values = check_locked(robot, options.locked) if options.locked else (np.zeros(n), np.zeros(n))
    tail = [options.rest_weight if options.rest is not None else 0.0, 1.0 if options.limit_margin else 0.0,
            options.max_step or 0.0, float(options.resolved_secondary_evals)]
    return np.concatenate([rest, mask, values, tail])


def with_skip(params, iparams, robot, skip: int) -> tuple[np.ndarray, np.ndarray]:
    """Copies of the packed arrays that make the loop reject its first ``skip`` answers."""
    if iparams.shape[0] < 9:
        n = robot.dof
        params = np.concatenate([params, np.zeros(3 * n + 4)])
        iparams = np.concatenate([iparams, np.zeros(2, dtype=np.int64)])
    else:
        params, iparams = params.copy(), iparams.copy()
    iparams[7] |= codes.SEC_SKIP
    iparams[8] = skip
    return params, iparams


def check_accept(accept):
    if not callable(accept):
        raise SolverInputError(f"accept: expected a function q -> bool, found {short_repr(accept)}")
    return accept


def solve_accepted(robot, target, q0, options, changes, accept) -> IKResult:
    """``robot.ik`` with an accept hook: the first answer accept(q) (a copy of q) approves; when
    it refuses every answer the solver finds, status "rejected" (q: the best iterate that was not
    refused). An accept that raises, or returns something other than a bool, stops the solve with
    one SolverInputError naming the answer."""
    check_accept(accept)
    resolved = robot.solver(options, **changes).options
    if resolved.history:
        raise SolverInputError("accept: not combined with history=True")
    target_arr, params, iparams = robot.prepare(target, options, **changes)
    q0_arr = robot.default_q0 if q0 is None else start_array(robot, q0)
    ws, info, _, _ = make_workspace(robot.module.WORKSPACE_SIZE, robot.dof)  # this call's own
    hist = np.empty((0, robot.dof + 1))
    solve = robot.module.solve_into
    for skip in range(resolved.resolved_max_restarts + 2):  # at most one answer per start
        p, ip = (params, iparams) if skip == 0 else with_skip(params, iparams, robot, skip)
        q_out = np.empty(robot.dof)
        solve(target_arr, q0_arr, p, ip, q_out, ws, hist)
        if info[0] == _INVALID:
            refuse(robot, target, q0)
        result = IKResult(q_out, info.tolist())
        if info[0] != _CONVERGED:
            return result
        try:
            verdict = accept(q_out.copy())
        except Exception as exc:  # the user's function: its error is reported once, as bad input
            raise SolverInputError(f"accept: raised {type(exc).__name__}: {clip(str(exc), 120)} on the answer "
                                   f"q = {_format_q(q_out)}") from None
        if not isinstance(verdict, (bool, np.bool_)):
            raise SolverInputError(f"accept: expected True or False, found {short_repr(verdict)} for the answer "
                                   f"q = {_format_q(q_out)}")
        if verdict:
            return result
    values = info.tolist()
    values[0] = float(codes.REJECTED)
    return IKResult(q_out, values)
