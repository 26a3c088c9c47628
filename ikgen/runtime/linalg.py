"""Small dense solves written out for numba: no numpy.linalg (needs scipy under numba and
costs microseconds of BLAS overhead at 6x6). All work in place on caller buffers."""
from __future__ import annotations

import numba


@numba.njit(inline="always")
def cholesky_solve(A, b, x, n):
    """Solve A x = b for the leading (n, n) block of a symmetric positive definite A,
    destroying its lower triangle (n is passed so that a constant n unrolls the loops).

    Returns False when a pivot is not positive (A not SPD to working precision)."""
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if not s > 0.0:
            return False
        d = s ** 0.5
        A[j, j] = d
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s / d
    for i in range(n):  # L y = b
        s = b[i]
        for k in range(i):
            s -= A[i, k] * x[k]
        x[i] = s / A[i, i]
    for i in range(n - 1, -1, -1):  # L^T x = y
        s = x[i]
        for k in range(i + 1, n):
            s -= A[k, i] * x[k]
        x[i] = s / A[i, i]
    return True


@numba.njit(inline="always")
def lu_solve(A, b, x, n, rel_pivot_tol):
    """Solve A x = b for the leading (n, n) block of A by Gaussian elimination with partial pivoting.

    A and b are destroyed. Returns False when a pivot is below ``rel_pivot_tol`` times the
    largest |A_ij| (singular to working precision): the caller reports it, nothing divides by 0."""
    scale = 0.0
    for i in range(n):
        for j in range(n):
            v = abs(A[i, j])
            if v > scale:
                scale = v
    if not scale > 0.0:
        return False
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        if not big > rel_pivot_tol * scale:
            return False
        if p != k:
            for j in range(n):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
            t = b[k]
            b[k] = b[p]
            b[p] = t
        for i in range(k + 1, n):
            f = A[i, k] / A[k, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
                b[i] -= f * b[k]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * x[j]
        x[i] = s / A[i, i]
    return True
