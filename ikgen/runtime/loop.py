"""The shared solver loop: Newton-Raphson (the lecture) and damped least squares, jitted end to
end. Generated modules call :func:`solve` from their own cached entry point with their fused
``fk_jacobian`` kernel and the residual of their task, so one loop serves every robot.

Packed arguments (few arguments keep the Python -> numba call cheap):
    params  float64[4 + m]: tol, lambda0 (damping lambda = lambda0 * mu * 1/2 |W e|^2), step_max (rad or m),
                        timeout (s of wall time for restarts; 0 = no limit; checked before each restart),
                        then the m task weights W (0 masks a component)
    iparams int64[7]:   method (0 newton, 1 dls), max_iter (total over restarts), max_restarts,
                        seed, frame (0 base, 1 tool; pose tasks), attempt_iter (dls: iterations per start),
                        global aids (dls; bits, codes.AID_*): 1 = start from the nearest table entry when it
                        is nearer than q0; 2 = move an iterate past a limit of a joint of ``wraps`` a turn
                        back inside (0: a local solve from q0 that clamps at the limits, ik_path's warm pass);
                        4 = start from the closed-form answer nearest q0 (full-pose targets of arms
                        with one: ``seed``)
    info    float64[8]: out: status, iterations, restarts, error, position error, orientation error,
                        number of history rows written, number of FK + Jacobian evaluations
    hist    float64[H, n + 1]: out: every iterate q (columns 0..n-1) and its error (column n);
                        H = 0 records nothing.
    scratch float64[scratch_size(n, m)]: work space, so that nothing is allocated per solve.
    wraps   bool[n]:     joints whose FK repeats every turn (2 pi) and whose limits span a turn (_project)
    table_q, table_f float64[K, n], float64[12 or m, K]: the module's start table, configurations
                        and (by column) their poses (rotation row-major, position) or task values;
                        rot_weight (m^2 per unit |dR|_F^2) ranks them (lie.pose_start_rank);
                        a q0 nearer than table_near is kept without ranking the table.
    seed, geometry      a closed-form start (runtime/analytic.py) and the arm's geometry for it;
                        analytic.no_seed for arms without one.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.core.imputils import impl_ret_borrowed
from numba.extending import intrinsic, overload
from numba.np.arrayobj import make_array, populate_array

from ikgen.runtime.codes import (  # noqa: F401  (re-exported: loop.CONVERGED etc.)
    AID_CLOSED_FORM,
    AID_START_TABLE,
    AID_WRAP_TURNS,
    CONVERGED,
    DLS,
    INVALID,
    MAX_ITER,
    NEWTON,
    NONFINITE,
    OUT_OF_LIMITS,
    SINGULAR,
    STALLED,
    STATUS_NAMES,
    TIMEOUT,
)
from ikgen.runtime.layout import STALL_WINDOW as _STALL_WINDOW
from ikgen.runtime.layout import CLOSED_FORM_WORK as _CLOSED_FORM_WORK
from ikgen.runtime.layout import START_TABLE_ROWS as _START_TABLE_ROWS
from ikgen.runtime.linalg import ldl_solve, lu_solve

TWO_PI = 2.0 * math.pi
_LAMBDA_MAX = 1e12   # relative damping beyond which a start is declared stuck
_LAMBDA_MIN = 1e-15  # relative floor: keeps A SPD, small enough not to slow quadratic convergence
# A start whose error fell by less than _STALL_DROP over the last _STALL_WINDOW iterations sits in
# a local minimum (traced on the UR5: such plateaus do not recover); restart instead of waiting.
# Scanned on 1000 UR5 and 1000 Panda problems with the start table (mean iterations): (2, 20%)
# 12.0 / 11.1, (2, 10%) 12.2 / 11.2, (3, 10%) 12.6 / 11.5, (3, 5%) 12.8 / 11.6, (4, 10%) 12.9 / 11.6;
# (2, 20%) was 2-6 % better than (3, 10%) on every robot in robots/ at 100 % success (the
# window lives in layout.py, which sizes the scratch buffer).
_STALL_DROP = 0.2


@intrinsic
def _monotonic_ns(typingctx):
    """clock_gettime(CLOCK_MONOTONIC) in ns, from nopython code. (numba.objmode would do, but it
    ties the cached code to the importing module's name, which differs between
    ``from generated import x`` and ``ikgen.load``.) Linux: CLOCK_MONOTONIC is 1."""
    def codegen(context, builder, signature, args):
        i64 = ir.IntType(64)
        timespec = ir.LiteralStructType([i64, i64])
        ts = cgutils.alloca_once(builder, timespec)
        fnty = ir.FunctionType(ir.IntType(32), [ir.IntType(32), timespec.as_pointer()])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        builder.call(fn, [ir.Constant(ir.IntType(32), 1), ts])
        sec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 0))
        nsec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 1))
        return builder.add(builder.mul(sec, ir.Constant(i64, 1_000_000_000)), nsec)
    return types.int64(), codegen


def view2d(arr, start, rows, cols):
    """The (rows, cols) C-contiguous view of arr[start:start + rows * cols] for a 1-D C-contiguous
    arr, sharing its memory. In Python (NUMBA_DISABLE_JIT=1) this is the slice and reshape; in
    compiled code it is pointer arithmetic (_view2d_ptr), because numba's reshape calls a helper in
    C (~35 ns a view, 0.17 us of a UR5 solve's set-up for its 5 views). No bounds check: callers
    size their buffers first (the entry points check ws, scratch_size sizes scratch)."""
    return arr[start:start + rows * cols].reshape((rows, cols))


@intrinsic
def _view2d_ptr(typingctx, arr, start, rows, cols):
    """view2d for compiled code (see view2d)."""
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C"):
        return None
    view = types.Array(arr.dtype, 2, "C")

    def codegen(context, builder, signature, args):
        source = make_array(signature.args[0])(context, builder, args[0])
        out = make_array(view)(context, builder)
        first, nrows, ncols = (context.cast(builder, v, t, types.intp) for v, t in zip(args[1:], signature.args[1:]))
        itemsize = context.get_constant(types.intp, context.get_abi_sizeof(context.get_data_type(view.dtype)))
        populate_array(out, data=builder.gep(source.data, [first]), shape=cgutils.pack_array(builder, [nrows, ncols]),
                       strides=cgutils.pack_array(builder, [builder.mul(ncols, itemsize), itemsize]),
                       itemsize=itemsize, meminfo=source.meminfo, parent=source.parent)
        return impl_ret_borrowed(context, builder, view, out._getvalue())

    return view(arr, start, rows, cols), codegen


@overload(view2d, inline="always")
def _view2d_compiled(arr, start, rows, cols):
    if isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C":
        return lambda arr, start, rows, cols: _view2d_ptr(arr, start, rows, cols)
    return None


@numba.njit(inline="always")
def _clock():
    """Monotonic wall time in seconds."""
    return _monotonic_ns() * 1e-9


@numba.njit(inline="always")
def _rand(state):
    """splitmix64: (a uniform float in [0, 1), the next uint64 state); deterministic per seed."""
    state = state + np.uint64(0x9E3779B97F4A7C15)
    z = state
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0), state


@numba.njit(inline="always")
def wrap_angle(x):
    """x wrapped into [-pi, pi)."""
    return x - TWO_PI * math.floor((x + math.pi) / TWO_PI)


@numba.njit(inline="always")
def _within(q, n, lower, upper, continuous):
    for i in range(n):
        if not continuous[i] and (q[i] < lower[i] or q[i] > upper[i]):
            return False
    return True


@numba.njit(inline="always")
def _project(q, n, lower, upper, continuous, wraps, clamp, wrap):
    """Continuous joints into [-pi, pi); with clamp, the others onto their limits, except that with
    wrap a joint of ``wraps`` past one limit moves a turn back (the same pose) when that lands
    within the limits. Clamping there held the UR5 URDF's +-2 pi joints at a limit while the
    solution lay a turn away: on 1000 UR5 problems wrapping cut mean iterations 12.1 -> 9.3 and
    restarts 1.29 -> 0.58 per solve."""
    for i in range(n):
        if continuous[i]:
            q[i] = wrap_angle(q[i])
        elif clamp:
            if q[i] < lower[i]:
                if wrap and wraps[i] and q[i] + TWO_PI <= upper[i]:
                    q[i] += TWO_PI
                else:
                    q[i] = lower[i]
            elif q[i] > upper[i]:
                if wrap and wraps[i] and q[i] - TWO_PI >= lower[i]:
                    q[i] -= TWO_PI
                else:
                    q[i] = upper[i]


@numba.njit(inline="always")
def _newton_step(J, e, weights, dq, A, b, m, n):
    """dq solving (W J) dq = W e: exactly for square J (the lecture's J^-1), minimum-norm for
    wide J, least squares for tall J. False when singular to working precision."""
    if m == n:
        for i in range(m):
            b[i] = weights[i] * e[i]
            for j in range(n):
                A[i, j] = weights[i] * J[i, j]
        return lu_solve(A, b, dq, m, 1e-12)
    if m < n:  # dq = J^T (J J^T)^-1 e
        for i in range(m):
            b[i] = weights[i] * e[i]
            for j in range(m):
                s = 0.0
                for k in range(n):
                    s += J[i, k] * J[j, k]
                A[i, j] = weights[i] * weights[j] * s
        y = b[m:]
        if not lu_solve(A, b, y, m, 1e-12):
            return False
        for k in range(n):
            s = 0.0
            for i in range(m):
                s += weights[i] * J[i, k] * y[i]
            dq[k] = s
        return True
    for i in range(n):  # dq = (J^T J)^-1 J^T e
        s = 0.0
        for k in range(m):
            s += weights[k] * weights[k] * J[k, i] * e[k]
        b[i] = s
        for j in range(n):
            s = 0.0
            for k in range(m):
                s += weights[k] * weights[k] * J[k, i] * J[k, j]
            A[i, j] = s
    return lu_solve(A, b, dq, n, 1e-12)


@numba.njit(inline="always")
def _normal_equations(J, e, weights, A, g, row, m, n):
    """Lower triangle of A = J^T W^2 J and g = J^T W^2 e; returns |W e|^2. row: (n,) scratch."""
    E = 0.0
    for i in range(n):
        g[i] = 0.0
        for j in range(i + 1):
            A[i, j] = 0.0
    for r in range(m):  # rows outermost: independent accumulators, no serial sums
        wr = weights[r]
        er = wr * e[r]
        E += er * er
        for i in range(n):
            row[i] = wr * J[r, i]
        for i in range(n):
            g[i] += row[i] * er
            for j in range(i + 1):
                A[i, j] += row[i] * row[j]
    return E


@numba.njit(inline="always")
def _damped_solve(q, A, g, M, rhs, dq, dinv, lam, scale, n, lower, upper, continuous, hold):
    """dq solving (A + lam I) dq = g, raising lam while the factorisation fails (J singular at a
    tiny error); False when even lam = _LAMBDA_MAX * scale fails. rhs: (2n,) scratch.

    A joint at a limit that the descent direction g pushes further out is held (its row and
    column dropped): a step there would only be clamped back, and the other joints would not
    make up for it. This active set is what lets the limited 7-joint arms converge from far:
    Panda mean iterations 40.6 -> 20.4, restarts 3.7 -> 1.7 per solve (1000 problems). Robots
    whose joints all turn a full circle or more (UR5: 19.4 -> 20.9 with it) pass hold=False."""
    held = rhs[n:2 * n]  # 1.0 for a held joint
    any_held = False
    for i in range(n if hold else 0):  # hold: a compile-time constant of the robot
        pushed_out = not continuous[i] and ((q[i] <= lower[i] and g[i] < 0.0) or (q[i] >= upper[i] and g[i] > 0.0))
        held[i] = 1.0 if pushed_out else 0.0
        any_held = any_held or pushed_out
    while lam < _LAMBDA_MAX * scale:
        for i in range(n):
            for j in range(i):
                M[i, j] = A[i, j]
            M[i, i] = A[i, i] + lam
            rhs[i] = g[i]
        if any_held:
            for i in range(n):
                if held[i] > 0.0:
                    for j in range(i):
                        M[i, j] = 0.0
                    for j in range(i + 1, n):
                        M[j, i] = 0.0
                    M[i, i] = 1.0
                    rhs[i] = 0.0
        if ldl_solve(M, rhs, dq, dinv, n):
            return True
        lam = max(10.0 * lam, 1e-12 * scale)
    return False


@numba.njit(inline="always")
def _next_nearest(dist, rows, last_d, last_row):
    """The table row after (last_d, last_row) in the order of (distance, row), or -1 when none is."""
    best = -1
    best_d = np.inf
    for k in range(rows):
        d = dist[k]
        if (d > last_d or (d == last_d and k > last_row)) and d < best_d:
            best = k
            best_d = d
    return best


@numba.njit(inline="always")
def _step(q, dq, step_max, n):
    """q += dq, scaled down so that no joint moves more than step_max."""
    big = 0.0
    for i in range(n):
        big = max(big, abs(dq[i]))
    shrink = step_max / big if big > step_max else 1.0
    for i in range(n):
        q[i] += shrink * dq[i]


@numba.njit(inline="always")
def _better(within, err, have_best, best_within, best):
    """Is an iterate better than the best so far? Within limits beats outside, then lower error."""
    return (not have_best) or (within and not best_within) or (within == best_within and err < best)


@numba.njit(inline="always")  # inlined into each generated entry point: the kernels become static calls
def solve(fkj, residual, rank, seed, n, m, lower, upper, continuous, wraps, hold, table_q, table_f, rot_weight,
          table_near, geometry, target, q0, params, iparams, F, J, scratch, q_out, info, hist):
    """Solve residual(fk(q)) = 0 from q0; see the module docstring for the packed arguments.

    fkj(q, F, J) fills the task value F and Jacobian J at q; residual(F, target, frame, J, e,
    weights, work) fills e and returns (error, position error, orientation error); rank(F, target,
    frame, weights, table_f, rot_weight, near, dist) returns q0's distance to the target and fills
    the start table's when q0's is at least near (lie.pose_start_rank); seed(geometry, target, q0,
    n, lower, upper, continuous, q, answers) writes a closed-form start into q (analytic.py).
    scratch: float64[scratch_size(n, m)] work space (nothing is allocated here, so a solve
    called from Python costs no allocation). The answer written to q_out is the best iterate
    found (within limits when one was); status CONVERGED means its own FK matched the target
    within tol and it is within limits.
    """
    weights = params[4:4 + m]
    # Inputs are checked here too, so a caller passing float64 arrays skips Python-side
    # validation; the facade turns INVALID into the precise SolverInputError.
    valid = True
    for i in range(n):
        if not math.isfinite(q0[i]) or (not continuous[i] and (q0[i] < lower[i] - 1e-12 or q0[i] > upper[i] + 1e-12)):
            valid = False
    for r in range(m):
        if not (weights[r] >= 0.0 and math.isfinite(weights[r])):
            valid = False
    if not valid:
        for i in range(n):
            q_out[i] = q0[i] if math.isfinite(q0[i]) else 0.0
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
    t_start = _clock() if timeout > 0.0 else 0.0
    evals = 0
    method = iparams[0]
    max_iter = iparams[1]
    max_restarts = iparams[2]
    frame = iparams[4]
    attempt_max = iparams[5]
    table_rows = min(table_q.shape[0], _START_TABLE_ROWS)
    use_table = method == DLS and (iparams[6] & AID_START_TABLE) != 0 and table_rows > 0
    wrap_turns = method == DLS and (iparams[6] & AID_WRAP_TURNS) != 0
    H = hist.shape[0]
    k = max(m, n)

    # work arrays: views into scratch (layout as in scratch_size)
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
    recent = scratch[o:o + _STALL_WINDOW]
    o += _STALL_WINDOW
    dist = scratch[o:o + _START_TABLE_ROWS]  # of the start table's rows to the target
    o += _START_TABLE_ROWS
    answers = scratch[o:o + _CLOSED_FORM_WORK]  # the closed-form starts compared (analytic.py)
    rng = np.uint64(iparams[3]) * np.uint64(0x2545F4914F6CDD1D) + np.uint64(1)

    for i in range(n):
        q[i] = q0[i]
    _project(q, n, lower, upper, continuous, wraps, method == DLS, False)
    if method == DLS and (iparams[6] & AID_CLOSED_FORM) != 0:
        # a closed form holds for the full pose only: not with a masked component
        full = True
        for r in range(m):
            full = full and weights[r] > 0.0
        if full:
            # q0's nearest exact answer: its pose is nearer than table_near, so the table is not
            # ranked; if it fails after all (a target out of reach), restarts rank the table
            if not seed(geometry, target, q0, n, lower, upper, continuous, q, answers):
                for i in range(n):  # no answer within the limits: q0 after all
                    q[i] = q0[i]
                _project(q, n, lower, upper, continuous, wraps, True, False)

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
    ranked = not use_table
    filled = False  # dist holds the table's distances
    last_d = -np.inf  # the last table row used as a start, and its distance
    last_row = -1

    while True:
        fkj(q, F, J)
        evals += 1
        if not ranked:
            # Start table: from a uniform random q0 only ~45 % of UR5 starts converge; from the
            # nearest of 128 tabled poses 67 % do, in fewer iterations. q0 is kept when its own
            # pose is the nearer one, and a warm start (nearer than table_near, ~1 % of the
            # reach) without ranking (~0.3 us); the restarts take the next nearest rows, then
            # random draws.
            ranked = True
            d0 = rank(F, target, frame, weights, table_f, rot_weight, table_near, dist)
            filled = d0 >= table_near
            row = _next_nearest(dist, table_rows, last_d, last_row) if filled else -1
            if row >= 0 and dist[row] < d0:
                last_d = dist[row]
                last_row = row
                for i in range(n):
                    q[i] = table_q[row, i]
                continue  # evaluated at the top (one FK call site keeps the compiled loop small)
        err, pos, rot = residual(F, target, frame, J, e, weights, work)
        attempt = 0
        scale = -1.0
        mu = 1.0          # damping multiplier of this start (see below)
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
            within = _within(q, n, lower, upper, continuous)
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
                if not _newton_step(J, e, weights, dq, M, b, m, n):
                    status = SINGULAR
                    break
                total += 1
                for i in range(n):
                    q[i] += dq[i]
                _project(q, n, lower, upper, continuous, wraps, False, False)
                fkj(q, F, J)
                evals += 1
                err, pos, rot = residual(F, target, frame, J, e, weights, work)
                continue
            # -- damped least squares: Levenberg-Marquardt with the damping of Chan & Lawrence
            # (lambda = lambda0 * mu * E, E = 1/2 |W e|^2), every step taken, projected onto the limits.
            # Damping tied to the error is heavy far from the target (gradient-like steps) and
            # vanishes near it (Gauss-Newton, quadratic convergence), with no rejected trial
            # evaluations: on 1000 UR5 problems 25 FK+J evaluations per solve against 43 for
            # accept/reject LM (lambda x10 / x0.1), median 10.5 us against 15.2 us.
            if attempt >= (4 * attempt_max if polishing else attempt_max):
                status = STALLED
                break
            if not polishing and attempt >= _STALL_WINDOW and err > (1.0 - _STALL_DROP) * recent[attempt % _STALL_WINDOW]:
                status = STALLED
                break
            recent[attempt % _STALL_WINDOW] = err
            attempt += 1
            total += 1
            E = _normal_equations(J, e, weights, A, g, dq, m, n)  # dq: scratch here
            if scale < 0.0:
                scale = 0.0
                for i in range(n):
                    scale = max(scale, A[i, i])
                scale = max(scale, 1e-30)
            # An error that grew means the step overshot (e.g. the elbow flipping back and forth
            # at a stretched-out singularity when the target is out of reach): damp harder until
            # it falls again. Steps are still all taken; rejecting them was slower (27 against
            # 22 iterations on 1000 UR5 problems).
            undo = False
            if not polishing:
                mu = max(0.5 * mu, 1.0) if E < E_prev else 2.0 * mu
            elif undone:  # back at the accepted point after an undo: keep the raised damping
                undone = False
            elif E < E_prev:  # the last pass is classic LM: the error at its minimum need not be 0
                if E_prev - E <= 1e-15 * E:
                    break  # at the minimum to working precision
                mu = max(0.25 * mu, 1e-9)
            else:  # ... and descends monotonically: undo a step that did not lower the error
                mu *= 8.0
                if mu >= _LAMBDA_MAX:
                    break  # no step lowers the error: at the minimum to working precision
                undo = True
            if undo:  # evaluated again below (one FK call site keeps the compiled loop small)
                undone = True
                for i in range(n):
                    q[i] = qt[i]
            else:
                E_prev = E
                lam = max(lambda0 * mu * 0.5 * E, _LAMBDA_MIN * scale)
                if not _damped_solve(q, A, g, M, b, dq, dinv, lam, scale, n, lower, upper, continuous, hold):
                    status = STALLED
                    break
                if polishing:
                    for i in range(n):
                        qt[i] = q[i]
                _step(q, dq, step_max, n)
                _project(q, n, lower, upper, continuous, wraps, True, wrap_turns)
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
        if timeout > 0.0 and _clock() - t_start > timeout:
            status = TIMEOUT
            break
        restarts += 1
        if use_table and not filled:  # q0 was a warm start that failed: rank the table now
            rank(F, target, frame, weights, table_f, rot_weight, -1.0, dist)
            filled = True
        row = _next_nearest(dist, table_rows, last_d, last_row) if use_table else -1
        if row >= 0:  # the next nearest table row, then random draws once the table is used up
            last_d = dist[row]
            last_row = row
            for i in range(n):
                q[i] = table_q[row, i]
        else:
            for i in range(n):
                u, rng = _rand(rng)
                q[i] = lower[i] + u * (upper[i] - lower[i])
        _project(q, n, lower, upper, continuous, wraps, method == DLS, False)

    if have_best:
        for i in range(n):
            q_out[i] = best_q[i]
        if status != CONVERGED and best < tol and best_within:
            status = CONVERGED  # an earlier iterate of this solve already met the target
    else:  # nothing finite was ever evaluated: hand back the (finite) start
        for i in range(n):
            q_out[i] = q0[i] if math.isfinite(q0[i]) else 0.0
    info[0] = status
    info[1] = total
    info[2] = restarts
    info[3] = best
    info[4] = best_pos
    info[5] = best_rot
    info[6] = rows
    info[7] = evals
