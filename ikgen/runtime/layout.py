"""Sizes of the work buffers the jitted loop carves its arrays from, and of the start table
(plain Python: the code generator imports it without numba)."""
from __future__ import annotations

STALL_WINDOW = 2  # iterations over which a DLS start must cut its error by loop.STALL_DROP
START_TABLE_ROWS = 128  # configurations in a generated module's start table (analysis/start_table.py)
# float64 entries of the closed-form families' geometry (runtime/family_geometry.py has the layouts)
THREE_PARALLEL_SIZE = 3 * 5 + 3 * 3 + 3 + 9 + 3 * 3 + 1 + 3  # 49
SPHERICAL_SIZE = 6 * 3 + 3 * 3 + 3 + 3 + 9 + 3 + 3  # 48
# most answers any closed-form family returns (a general 6R has at most 16); the rows of an
# ``<family>_all`` call's q_out and exact_out
# The loop's floating-point flags (its cached helpers and its bound copy; the generated entry points
# spell out the same set): reassoc/contract let LLVM vectorise small dot products; no "no-NaN"
# assumptions, so finiteness checks stay valid.
LOOP_FASTMATH = {"reassoc", "contract"}  # numba takes a set (not a frozenset); never modified
CLOSED_FORM_MAX_ANSWERS = 16
CLOSED_FORM_ROW = 14  # per answer in a seed's work: cos and sin of its 6 joints, exact flag, distance
CLOSED_FORM_WORK = CLOSED_FORM_MAX_ANSWERS * CLOSED_FORM_ROW  # a seed's work (closed_form_pick.py)


def scratch_size(n: int, m: int) -> int:
    """float64 entries of the ``scratch`` buffer of ``loop.solve`` for n joints and an m-row task:
    q, dq, best q, gradient, reciprocal pivots, the last q (n each), error (m), J^T W J (n x n), the factored
    matrix (k x k) and a right-hand side (2k) with k = max(m, n), a 3x3 work matrix, the stall window,
    the distances of the start table's rows to the target, the closed-form answers compared, the
    secondary objective's descent direction (n)."""
    k = max(m, n)
    return 6 * n + m + n * n + k * k + 2 * k + 9 + STALL_WINDOW + START_TABLE_ROWS + CLOSED_FORM_WORK + n


# ---- a generated module's ``all_at`` (ik_all's call, its arrays by address: Python passes ints) ----
# settings, float64: lower (n), upper (n), params (4 + m), params_full (4 + m), aparams (8),
# metric_w (n); iparams, int64: ip_each (ALL_AT_IPARAMS), ip_full (ALL_AT_IPARAMS); buffers,
# float64: ws (the module's WORKSPACE_SIZE), raw_q (R, 3 n), raw_exact (R), base (B, n),
# base_meta (B, 8), q_out (C, n), meta (C, 8), summary (all_summary_size(n)), packed
# (all_packed_size(n, C)), with R = CLOSED_FORM_MAX_ANSWERS and B, C the call's base_rows and rows
# (all_solutions_core has what each holds; settings_at and buffers_at there are the compiled views).
ALL_AT_IPARAMS = 7
# all_at's return value: the number of answers in the low ALL_COUNT_BITS bits, above them the
# summary's flags (ALL_COMPLETE, ALL_SINGULAR, ALL_CLOSED_FORM) and the number of candidates
# (from bit ALL_CANDIDATES_SHIFT); negative: q0 refused (nothing written)
ALL_COUNT_BITS = 32
ALL_COMPLETE = 1 << 32
ALL_SINGULAR = 1 << 33
ALL_CLOSED_FORM = 1 << 34
ALL_CANDIDATES_SHIFT = 35
ALL_TARGET_ROOM = 16  # the packed result's copy of the target: a (4, 4) pose or up to 16 task values


def all_summary_size(n: int) -> int:
    """float64 entries of ik_all's summary (8 outputs, then scratch)."""
    return 8 + 2 * n + max(n * n, 3 * n, 8)


def all_settings_size(n: int, m: int) -> int:
    """float64 entries of all_at's settings."""
    return 2 * n + 2 * (4 + m) + 8 + n


def all_packed_size(n: int, rows: int) -> int:
    """float64 entries of all_at's packed result for up to ``rows`` answers: for k answers, q (k, n)
    row by row, then meta (k, 8), then the target (ALL_TARGET_ROOM entries); a multiple of n, so
    that Python reads it as rows of n (the answers are its first k rows)."""
    size = rows * (n + 8) + ALL_TARGET_ROOM
    return -(-size // n) * n


def all_buffers_size(ws_size: int, n: int, base_rows: int, rows: int) -> int:
    """float64 entries of all_at's buffers."""
    R = CLOSED_FORM_MAX_ANSWERS
    return (ws_size + R * 3 * n + R + base_rows * (n + 8) + rows * (n + 8) + all_summary_size(n)
            + all_packed_size(n, rows))


def all_buffer_views(block, ws_size: int, n: int, base_rows: int, rows: int) -> tuple:
    """(ws, raw_q, raw_exact, base, base_meta, q_out, meta, summary, packed): views of a float64
    block of all_buffers_size entries, in all_at's layout (the Python side's names for the same
    memory; packed as rows of n)."""
    R = CLOSED_FORM_MAX_ANSWERS
    views, o = [], 0
    for shape in ((ws_size,), (R, 3 * n), (R,), (base_rows, n), (base_rows, 8), (rows, n), (rows, 8),
                  (all_summary_size(n),), (all_packed_size(n, rows) // n, n)):
        size = shape[0] * (shape[1] if len(shape) > 1 else 1)
        views.append(block[o:o + size].reshape(shape))
        o += size
    return tuple(views)


# The free-joint closed form (runtime/free_joint.py): the spherical families a 7-joint arm's chain
# with one joint locked may belong to, by code (variant + 4 if mirrored, spherical.py's variants)
FREE_KINDS = ("spherical_two_parallel", "spherical_two_intersecting", "spherical_two_intersecting_prismatic",
              "spherical", "spherical_two_parallel_mirrored", "spherical_two_intersecting_mirrored",
              "spherical_two_intersecting_prismatic_mirrored", "spherical_mirrored")
# a free-joint ik_all call's buffer: k, v, flags (8), the packed geometry, the 6-joint answers and flags
# (the 6-joint answers as rows of 18: angles, cosines, sines)
FREE_BUFFER = 8 + SPHERICAL_SIZE + CLOSED_FORM_MAX_ANSWERS * 18 + CLOSED_FORM_MAX_ANSWERS


def free_geometry_size(n: int) -> int:
    """float64 entries of a module's FREE_JOINT_GEOMETRY for n joints (runtime/free_joint.py)."""
    return 8 * n + 16 + 2
