"""The step rules of the solver loop: the Newton step, the damped least-squares step and the
step-length limit. All work in place on the loop's scratch arrays (nothing is allocated).

Notation: J (m, n) the Jacobian, e (m,) the residual, W = diag(weights) the task weights,
q (n,) the joints, dq (n,) the step.
"""
from __future__ import annotations

import numba

from ikgen.runtime.layout import LOOP_FASTMATH
from ikgen.runtime.linalg import ldl_solve, lu_solve

LAMBDA_MAX = 1e12   # relative damping beyond which a start is declared stuck
LAMBDA_MIN = 1e-15  # relative floor: keeps A SPD, small enough not to slow quadratic convergence


@numba.njit(cache=True, fastmath=LOOP_FASTMATH)
def newton_step(J, e, weights, dq, A, b, m, n):
    """dq solving (W J) dq = W e: exactly for square J (the lecture's dq = J^-1 e), minimum-norm
    for wide J (dq = (WJ)^T ((WJ)(WJ)^T)^-1 W e), least squares for tall J
    (dq = ((WJ)^T (WJ))^-1 (WJ)^T W e). A (max(m, n) square) and b (2 max(m, n)) are scratch.
    False when singular to working precision."""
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


@numba.njit(inline="always")  # per iteration: inlined into the bound loop (as a call it measured slower)
def normal_equations(J, e, weights, A, g, row, m, n):
    """The lower triangle of A = J^T W^2 J and g = J^T W^2 e; returns |W e|^2. row: (n,) scratch."""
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


@numba.njit(inline="always")  # per iteration: inlined into the bound loop (as a call it measured slower)
def damped_solve(q, A, g, M, rhs, dq, dinv, lam, scale, n, lower, upper, continuous, hold, lock_mask, locked, bias,
                 biased):
    """dq solving (A + lam I) dq = g (Levenberg-Marquardt), raising lam (x10, at least
    1e-12 scale) while the factorisation fails (J singular at a tiny error); False when even
    lam = LAMBDA_MAX * scale fails. M (n, n) is scratch, rhs: (2n,) scratch.

    With ``hold``, a joint at a limit that the descent direction g pushes further out is held
    (its row and column dropped, dq_i = 0): a step there would only be clamped back, and the
    other joints would not make up for it. This active set lets limited 7-joint arms converge
    from far; robots whose joints all turn a full circle or more pass hold=False. With
    ``locked``, the joints with lock_mask > 0 are held the same way, always (dq_i = 0 exactly).

    With ``biased``, (A + lam I) dq = g + lam bias: the damping pulls the step toward ``bias``
    (the descent direction of the rest posture's cost) instead of toward 0, i.e. dq minimises
    |J dq - e|_W^2 + lam |dq - bias|^2. Along directions the task does not see (the Jacobian's null
    space) the step is the bias itself; along those it sees, the task's step, as before."""
    held = rhs[n:2 * n]  # 1.0 for a held joint
    any_held = False
    for i in range(n if (hold or locked) else 0):  # hold: a compile-time constant of the robot
        pushed_out = (locked and lock_mask[i] > 0.0) or (
            hold and not continuous[i] and ((q[i] <= lower[i] and g[i] < 0.0) or (q[i] >= upper[i] and g[i] > 0.0)))
        held[i] = 1.0 if pushed_out else 0.0
        any_held = any_held or pushed_out
    while lam < LAMBDA_MAX * scale:
        for i in range(n):
            for j in range(i):
                M[i, j] = A[i, j]
            M[i, i] = A[i, i] + lam
            rhs[i] = g[i] + lam * bias[i] if biased else g[i]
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


@numba.njit(inline="always")  # per iteration: inlined into the bound loop (as a call it measured slower)
def limited_step(q, dq, step_max, n):
    """q += s dq with s = min(1, step_max / max_i |dq_i|): no joint moves more than step_max."""
    big = 0.0
    for i in range(n):
        big = max(big, abs(dq[i]))
    shrink = step_max / big if big > step_max else 1.0
    for i in range(n):
        q[i] += shrink * dq[i]
