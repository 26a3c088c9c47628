"""The shared solver loop: Newton-Raphson (the lecture) and damped least squares, jitted end to
end; this module is the start / restart state machine, the step rules are in ``steps``.
Each generated module binds :func:`solve` to its fused ``fk_jacobian`` kernel, the residual of its
task and its constants (:func:`bind`) and calls the bound copy from its cached entry points, so
one loop serves every robot.

Packed arguments (few arguments keep the Python -> numba call cheap):
    params  float64[4 + m]: tol, lambda0 (damping lambda = lambda0 * damping_scale * 1/2 |W e|^2),
                        step_max (rad or m), timeout (s of wall time for restarts; 0 = no limit;
                        checked before each restart), then the m task weights W (0 masks a component), then, when
                        iparams[7] is not 0, the answer-choice values (secondary.py): rest (n), lock
                        mask (n; > 0 locks), lock values (n), rest weight, margin weight, max move from
                        q0 (0: none), evaluations of the null-space refinement
    iparams int64[7 or 9]:   method (0 newton, 1 dls), max_iter (total over restarts), max_restarts,
                        rng seed (of the random restarts), frame (0 base, 1 tool; pose tasks),
                        attempt_iter (dls: iterations per start), global aids (dls; bits, codes.AID_*):
                        1 = start from the nearest table entry when it is nearer than q0; 2 = move an
                        iterate past a limit of a joint of ``wraps`` a turn back inside (0: a local
                        solve from q0 that clamps at the limits, ik_path's warm pass); 4 = start from
                        the closed-form answer nearest q0 (full-pose targets of arms with one);
                        optional: answer-choice bits (codes.SEC_*), answers to reject (SEC_SKIP)
    info    float64[8]: out: status, iterations, restarts, error, position error, orientation error,
                        number of history rows written, number of FK + Jacobian evaluations
    hist    float64[H, n + 1]: out: every iterate q (columns 0..n-1) and its error (column n);
                        H = 0 records nothing.
    scratch float64[layout.scratch_size(n, m)]: work space, so that nothing is allocated per solve.

The robot's kernels and constants (bound from its generated module):
    n, m                the joint count and the task dimension
    lower, upper, continuous, wraps   float64[n] limits, bool[n] joints without limits, bool[n]
                        joints whose FK repeats every turn (2 pi) and whose limits span a turn
                        (joint_space.project)
    hold                bool: some joint turns less than a circle (steps.damped_solve holds joints
                        at their limits)
    table_q, table_f    float64[K, n], float64[12 or m, K]: the start table, configurations and
                        (by column) their poses (rotation row-major, position) or task values
    rot_weight          m^2 per unit |dR|_F^2 in the table ranking (lie.pose_start_rank)
    table_near          a q0 whose distance to the target is below this is kept without ranking
    closed_form_start, closed_form_geometry   a closed-form start (closed_form.three_parallel_seed)
                        and the arm's geometry for it; closed_form.no_seed for arms without one.
"""
from __future__ import annotations

import math
import types

import numba
import numpy as np

from ikgen.runtime._numba_ext import monotonic_seconds, view2d
from ikgen.runtime.codes import (
    AID_CLOSED_FORM,
    AID_START_TABLE,
    AID_WRAP_TURNS,
    BEYOND_MAX_STEP,
    CONVERGED,
    DLS,
    INVALID,
    MAX_ITER,
    NEWTON,
    NONFINITE,
    OUT_OF_LIMITS,
    REJECTED,
    SEC_LOCKED,
    SEC_MAX_STEP,
    SEC_REST,
    SEC_SECONDARY,
    SEC_SKIP,
    SINGULAR,
    STALLED,
    TIMEOUT,
)
from ikgen.runtime.joint_space import project, rand, rng_state, within_limits
from ikgen.runtime.layout import CLOSED_FORM_WORK, LOOP_FASTMATH, STALL_WINDOW, START_TABLE_ROWS
from ikgen.runtime.secondary import apply_lock, cost_and_step, largest_move, refine
from ikgen.runtime.starts import finite_start, inputs_valid, next_nearest, start_from_closed_form
from ikgen.runtime.steps import LAMBDA_MAX, LAMBDA_MIN, damped_solve, limited_step, newton_step, normal_equations

# A start whose error fell by less than STALL_DROP over the last layout.STALL_WINDOW iterations
# sits in a local minimum (such plateaus do not recover): restart instead of waiting.
STALL_DROP = 0.2
FLOAT_MAX = 1.7976931348623157e308  # the largest finite float64


@numba.njit(inline="always")
def _better(within, err, have_best, best_within, best):
    """Is an iterate better than the best so far? Within limits beats outside, then lower error."""
    return (not have_best) or (within and not best_within) or (within == best_within and err < best)


# The robot's kernels and constants, read by solve's body as globals. bind() gives each robot a
# copy of solve whose globals are its own: numba then calls the kernels statically, folds the
# constants (n and m fix every small loop's trip count) and caches the copy with the generated
# module. Passing the kernels as arguments instead keeps numba from caching (a function value is
# a run-time address), and inlining the loop into each entry point at numba's level costs
# 25-30 s of compile time per robot (numba copies the inlined IR block by block).
fkj = residual = rank = closed_form_start = None
n = m = 0
wraps = table_q = table_f = closed_form_geometry = None
rot_weight = table_near = 0.0


# The pull toward a rest posture (measured on the Panda and iiwa, docs/redundancy.md): it acts
# while the error is above PULL_UNTIL (near the answer it would keep the iterations drifting along
# the self-motion and delay convergence) and in the first PULL_RESTARTS starts only (the later
# ones run plain, so the pull costs no success)
PULL_UNTIL = 1e-3
PULL_RESTARTS = 3


def solve(lower, upper, continuous, hold, target, q0, params, iparams, F, J, scratch, q_out, info, hist):
    """Solve residual(fk(q)) = 0 from q0, for the robot bound by :func:`bind`; see the module
    docstring for the packed arguments (lower, upper, continuous, hold: the limits the solve keeps,
    the robot's own or narrower ones).

    fkj(q, F, J) fills the task value F and Jacobian J at q; residual(F, target, frame, J, e,
    weights, work) fills e and returns (error, position error, orientation error); rank(F, target,
    frame, weights, table_f, rot_weight, near, dist) returns q0's distance to the target and fills
    the start table's when q0's is at least near (lie.pose_start_rank); closed_form_start(geometry,
    target, q0, locked, lower, upper, continuous, q, answers) writes a closed-form start into q
    (family_solvers.py; locked: the one locked joint, its value in q, or -1). Nothing is
    allocated here, so a solve called from Python costs no allocation. The answer written to
    q_out is the best iterate found (within limits when one was); status CONVERGED means its own
    FK matched the target within tol and it is within limits.
    """
    weights = params[4:4 + m]
    flags = iparams[7] if iparams.shape[0] > 7 else 0
    xo = 4 + m  # the answer-choice values (flags != 0)
    short = flags != 0 and (params.shape[0] < xo + 3 * n + 4 or iparams.shape[0] < 9)
    # Inputs are checked here too, so a caller passing float64 arrays skips Python-side
    # validation; the facade turns INVALID into the precise SolverInputError.
    if short or not inputs_valid(q0, weights, n, m, lower, upper, continuous):
        finite_start(q0, n, q_out)
        info[0] = INVALID
        for k in range(1, 8):
            info[k] = 0.0
        info[3] = np.inf
        info[4] = np.inf
        info[5] = np.inf
        return
    tol = params[0]
    lambda0 = params[1]
    step_max = params[2]
    timeout = params[3]
    t_start = monotonic_seconds() if timeout > 0.0 else 0.0
    evals = 0
    method = iparams[0]
    max_iter = iparams[1]
    max_restarts = iparams[2]
    frame = iparams[4]
    attempt_max = iparams[5]
    table_rows = min(table_q.shape[0], START_TABLE_ROWS)
    use_table = method == DLS and (iparams[6] & AID_START_TABLE) != 0 and table_rows > 0
    wrap_turns = method == DLS and (iparams[6] & AID_WRAP_TURNS) != 0
    H = hist.shape[0]
    k = max(m, n)

    # work arrays: views into scratch (layout as in layout.scratch_size)
    q = scratch[0:n]
    dq = scratch[n:2 * n]
    best_q = scratch[2 * n:3 * n]
    g = scratch[3 * n:4 * n]
    dinv = scratch[4 * n:5 * n]
    qt = scratch[5 * n:6 * n]
    o = 6 * n
    e = scratch[o:o + m]
    o += m
    A = view2d(scratch, o, n, n)
    o += n * n
    M = view2d(scratch, o, k, k)
    o += k * k
    b = scratch[o:o + 2 * k]
    o += 2 * k
    work = view2d(scratch, o, 3, 3)
    o += 9
    recent = scratch[o:o + STALL_WINDOW]
    o += STALL_WINDOW
    dist = scratch[o:o + START_TABLE_ROWS]  # of the start table's rows to the target
    o += START_TABLE_ROWS
    answers = scratch[o:o + CLOSED_FORM_WORK]  # the closed-form starts compared (closed_form.py)
    o += CLOSED_FORM_WORK
    bias = scratch[o:o + n]  # the pull toward the rest posture: -grad of its cost at q
    rng = rng_state(iparams[3])
    lock_mask = params[xo + n:xo + 2 * n]
    lock_value = params[xo + 2 * n:xo + 3 * n]
    locked = (flags & SEC_LOCKED) != 0
    max_move = params[xo + 3 * n + 2] if (flags & SEC_MAX_STEP) != 0 else 0.0
    skip = iparams[8] if (flags & SEC_SKIP) != 0 else 0
    # rest: in the first starts every DLS step is damped toward the rest posture
    # (steps.damped_solve), so the iterations drift toward it along the answers they approach, at
    # no extra evaluation; the refinement after convergence (secondary_evals) can finish the job
    pulled = method == DLS and (flags & SEC_REST) != 0
    rest = params[xo:xo + n]
    rest_weight = params[xo + 3 * n] if pulled else 0.0
    skipped = 0
    found_far = False

    for i in range(n):
        q[i] = q0[i]
    project(q, n, lower, upper, continuous, wraps, method == DLS, False)
    apply_lock(q, n, lock_mask, lock_value, locked)  # a free-joint closed form reads the locked value in q
    if method == DLS and (iparams[6] & AID_CLOSED_FORM) != 0:
        # a redundant arm asked for a rest posture starts from the closed-form answer nearest it
        # (a free-joint closed form at the rest value of its joint): nearest q0, it would meet
        # the target at once and leave the pull nothing to do
        toward_rest = pulled and not locked and n > m
        reference = rest if toward_rest else q0
        if toward_rest:
            for i in range(n):
                q[i] = rest[i]
        start_from_closed_form(closed_form_start, closed_form_geometry, target, reference, n, m, weights, lower,
                                upper, continuous, wraps, q, answers, lock_mask, locked)
        apply_lock(q, n, lock_mask, lock_value, locked)

    total = 0
    restarts = 0
    rows = 0
    status = MAX_ITER
    best = np.inf
    best_pos = np.inf
    best_rot = np.inf
    best_within = False
    have_best = False
    polishing = False
    ranked = not use_table or max_move > 0.0  # a bounded move starts from q0 itself
    filled = False  # dist holds the table's distances
    last_d = -np.inf  # the last table row used as a start, and its distance
    last_row = -1

    while True:
        fkj(q, F, J)
        evals += 1
        if not ranked:
            # Start table: q0 is kept when its own pose is the nearer one, and a warm start
            # (nearer than table_near, ~1 % of the reach) without ranking; the restarts take the
            # next nearest rows, then random draws.
            ranked = True
            d0 = rank(F, target, frame, weights, table_f, rot_weight, table_near, dist)
            filled = d0 >= table_near
            row = next_nearest(dist, table_rows, last_d, last_row) if filled else -1
            if row >= 0 and dist[row] < d0:
                last_d = dist[row]
                last_row = row
                for i in range(n):
                    q[i] = table_q[row, i]
                apply_lock(q, n, lock_mask, lock_value, locked)
                continue  # evaluated at the top (one FK call site keeps the compiled loop small)
        err, pos, rot = residual(F, target, frame, J, e, weights, work)
        attempt = 0
        damping_unit = -1.0  # the largest diagonal entry of J^T W^2 J at this start
        damping_scale = 1.0  # the damping multiplier of this start (see below)
        E_prev = np.inf
        undone = False
        while True:
            if not math.isfinite(err):
                status = NONFINITE
                break
            if rows < H:
                for i in range(n):
                    hist[rows, i] = q[i]
                hist[rows, n] = err
                rows += 1
            within = within_limits(q, n, lower, upper, continuous)
            if flags != 0 and err < tol and within:  # an answer: is it far from q0, or rejected?
                if max_move > 0.0 and largest_move(q, q0, n, continuous, lock_mask, locked) > max_move:
                    found_far = True  # kept as the best when it is (the result shows it), not converged
                    if _better(within, err, have_best, best_within, best):
                        have_best, best, best_pos, best_rot, best_within = True, err, pos, rot, within
                        for i in range(n):
                            best_q[i] = q[i]
                    status = BEYOND_MAX_STEP
                    break
                if skipped < skip:  # refused by the accept hook in an earlier call: the next start
                    skipped += 1
                    status = REJECTED
                    break
                have_best, best, best_pos, best_rot, best_within = True, err, pos, rot, within
                for i in range(n):
                    best_q[i] = q[i]
                status = CONVERGED
                break
            if _better(within, err, have_best, best_within, best):
                have_best = True
                best = err
                best_pos = pos
                best_rot = rot
                best_within = within
                for i in range(n):
                    best_q[i] = q[i]
            if err < tol:
                status = CONVERGED if within else OUT_OF_LIMITS
                break
            if total >= max_iter:
                status = MAX_ITER
                break
            if method == NEWTON:
                if not newton_step(J, e, weights, dq, M, b, m, n):
                    status = SINGULAR
                    break
                total += 1
                for i in range(n):
                    q[i] += dq[i]
                project(q, n, lower, upper, continuous, wraps, False, False)
                fkj(q, F, J)
                evals += 1
                err, pos, rot = residual(F, target, frame, J, e, weights, work)
                continue
            # -- damped least squares: Levenberg-Marquardt with the damping of Chan & Lawrence
            # (lambda = lambda0 * damping_scale * E, E = 1/2 |W e|^2), every step taken, projected
            # onto the limits. Damping tied to the error is heavy far from the target
            # (gradient-like steps) and vanishes near it (Gauss-Newton, quadratic convergence),
            # with no rejected trial evaluations.
            if attempt >= (4 * attempt_max if polishing else attempt_max):
                status = STALLED
                break
            if not polishing and attempt >= STALL_WINDOW and err > (1.0 - STALL_DROP) * recent[attempt % STALL_WINDOW]:
                status = STALLED
                break
            recent[attempt % STALL_WINDOW] = err
            attempt += 1
            total += 1
            E = normal_equations(J, e, weights, A, g, dq, m, n)  # dq: scratch here
            E = min(E, FLOAT_MAX)  # |W e|^2 overflows beyond |e| ~1e154: the largest float is as far
            if damping_unit < 0.0:
                damping_unit = 0.0
                for i in range(n):
                    damping_unit = max(damping_unit, A[i, i])
                damping_unit = max(damping_unit, 1e-30)
            # An error that grew means the step overshot (e.g. the elbow flipping back and forth
            # at a stretched-out singularity when the target is out of reach): damp harder until
            # it falls again. Steps are still all taken (rejecting them costs more iterations).
            undo = False
            if not polishing:
                damping_scale = max(0.5 * damping_scale, 1.0) if E < E_prev else 2.0 * damping_scale
            elif undone:  # back at the accepted point after an undo: keep the raised damping
                undone = False
            elif E < E_prev:  # the last pass is classic LM: the error at its minimum need not be 0
                if E_prev - E <= 1e-15 * E:
                    break  # at the minimum to working precision
                damping_scale = max(0.25 * damping_scale, 1e-9)
            else:  # ... and descends monotonically: undo a step that did not lower the error
                damping_scale *= 8.0
                if damping_scale >= LAMBDA_MAX:
                    break  # no step lowers the error: at the minimum to working precision
                undo = True
            if undo:  # evaluated again below (one FK call site keeps the compiled loop small)
                undone = True
                for i in range(n):
                    q[i] = qt[i]
            else:
                E_prev = E
                lam = max(lambda0 * damping_scale * 0.5 * E, LAMBDA_MIN * damping_unit)
                pull = pulled and restarts < PULL_RESTARTS and not polishing and err > PULL_UNTIL
                if pull:
                    cost_and_step(q, n, lower, upper, continuous, rest, rest_weight, 0.0, lock_mask, locked, bias)
                if not damped_solve(q, A, g, M, b, dq, dinv, lam, damping_unit, n, lower, upper, continuous, hold,
                                    lock_mask, locked, bias, pull):
                    status = STALLED
                    break
                if polishing:
                    for i in range(n):
                        qt[i] = q[i]
                limited_step(q, dq, step_max, n)
                project(q, n, lower, upper, continuous, wraps, True, wrap_turns)
            fkj(q, F, J)
            evals += 1
            err, pos, rot = residual(F, target, frame, J, e, weights, work)
        if status == CONVERGED or polishing or total >= max_iter:
            break
        if restarts >= max_restarts:
            if method != DLS or not have_best or status != STALLED:
                break
            # Out of restarts, not converged (e.g. an unreachable target): one last pass from the
            # best iterate without the stall rule, so that the answer is the nearest point the
            # iterations settle on and not wherever a start was cut off.
            polishing = True
            for i in range(n):
                q[i] = best_q[i]
            continue
        if timeout > 0.0 and monotonic_seconds() - t_start > timeout:
            status = TIMEOUT
            break
        restarts += 1
        if use_table and not filled:  # q0 was a warm start that failed: rank the table now
            rank(F, target, frame, weights, table_f, rot_weight, -1.0, dist)
            filled = True
        row = next_nearest(dist, table_rows, last_d, last_row) if use_table else -1
        if row >= 0:  # the next nearest table row, then random draws once the table is used up
            last_d = dist[row]
            last_row = row
            for i in range(n):
                q[i] = table_q[row, i]
        else:
            for i in range(n):
                u, rng = rand(rng)
                q[i] = lower[i] + u * (upper[i] - lower[i])
        project(q, n, lower, upper, continuous, wraps, method == DLS, False)
        apply_lock(q, n, lock_mask, lock_value, locked)

    if have_best:
        if status != CONVERGED and best < tol and best_within:
            # an earlier iterate of this solve already met the target (and is near enough q0)
            status = CONVERGED if not found_far else BEYOND_MAX_STEP
        if status == SINGULAR or status == STALLED or status == MAX_ITER or status == REJECTED:
            status = BEYOND_MAX_STEP if found_far else (REJECTED if skipped > 0 else status)
        if status == CONVERGED and (flags & SEC_SECONDARY) != 0 and params[xo + 3 * n + 3] >= 1.0:
            used, best, best_pos, best_rot = refine(fkj, residual, best_q, q0, target, frame, tol, params, xo, flags,
                                                    n, lower, upper, continuous, wraps, F, J, e, work, A, g, M, b,
                                                    dq, dinv, q, qt)
            evals += used
        for i in range(n):
            q_out[i] = best_q[i]
    else:  # nothing finite was ever evaluated: hand back the (finite) start
        finite_start(q0, n, q_out)
    info[0] = status
    info[1] = total
    info[2] = restarts
    info[3] = best
    info[4] = best_pos
    info[5] = best_rot
    info[6] = rows
    info[7] = evals


def bind(module_globals, fkj, residual, rank, closed_form_start, n, m, wraps, table_q, table_f, rot_weight,
         table_near, closed_form_geometry):
    """:func:`solve` for one robot, jitted: ``_solve_core(lower, upper, continuous, hold, target, q0,
    params, iparams, F, J, scratch, q_out, info, hist)`` of the generated module whose
    ``globals()`` is module_globals (the robot's constants as the module docstring lists them).

    The copy is a function of that module as far as numba's cache goes: its cache files sit with
    the module's, keyed by the module's file (rewritten whenever this runtime changes, see
    RUNTIME_SHA256) and its name (numba_cache.NameKeyedLocator)."""
    bound = dict(solve.__globals__)
    bound.update(__name__=module_globals["__name__"], fkj=fkj, residual=residual, rank=rank,
                 closed_form_start=closed_form_start, n=n, m=m, wraps=wraps, table_q=table_q, table_f=table_f,
                 rot_weight=rot_weight, table_near=table_near, closed_form_geometry=closed_form_geometry)
    names = {"co_filename": module_globals["__file__"], "co_name": "_solve_core"}
    if hasattr(solve.__code__, "co_qualname"):
        names["co_qualname"] = "_solve_core"
    function = types.FunctionType(solve.__code__.replace(**names), bound, "_solve_core")
    function.__qualname__ = "_solve_core"
    function.__doc__ = solve.__doc__
    return numba.njit(cache=True, fastmath=LOOP_FASTMATH)(function)
