"""Sizes of the work buffers the jitted loop carves its arrays from, and of the start table
(plain Python: the code generator imports it without numba)."""
from __future__ import annotations

STALL_WINDOW = 2  # iterations over which a DLS start must cut its error by 20 % (loop.py)
START_TABLE_ROWS = 128  # configurations in a generated module's start table (codegen/starts.py)


def scratch_size(n: int, m: int) -> int:
    """float64 entries of the ``scratch`` buffer of ``loop.solve`` for n joints and an m-row task:
    q, dq, best q, gradient, reciprocal pivots, the last q (n each), error (m), J^T W J (n x n), the factored
    matrix (k x k) and a right-hand side (2k) with k = max(m, n), a 3x3 work matrix, the stall window,
    the distances of the start table's rows to the target."""
    k = max(m, n)
    return 6 * n + m + n * n + k * k + 2 * k + 9 + STALL_WINDOW + START_TABLE_ROWS
