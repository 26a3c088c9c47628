"""Where a start of the solver loop comes from, besides q0 and the random draws: the start
table's rows in order of their distance to the target, and the closed-form answer nearest q0.
Jitted helpers of ``loop.solve``."""
from __future__ import annotations

import math

import numba
import numpy as np

from ikgen.runtime.joint_space import project
from ikgen.runtime.layout import LOOP_FASTMATH


@numba.njit(cache=True, fastmath=LOOP_FASTMATH)
def next_nearest(dist, rows, last_d, last_row):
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
def start_from_closed_form(closed_form_start, closed_form_geometry, target, q0, n, m, weights, lower, upper,
                            continuous, wraps, q, answers, lock_mask, locked):
    """q = the closed-form answer nearest q0 when the target is a full pose (no masked
    component); q0 projected onto the limits when no answer lies within them. The start is told
    the one locked joint (its value already in q; -1: none, -2: more than one), which only a
    free-joint closed form (free_joint.py) uses."""
    full = True
    for r in range(m):
        full = full and weights[r] > 0.0
    if full:
        which = -1
        if locked:
            for i in range(n):
                if lock_mask[i] > 0.0:
                    which = i if which == -1 else -2
        # q0's nearest exact answer: its pose is nearer than table_near, so the table is not
        # ranked; if it fails after all (a target out of reach), restarts rank the table
        if which == -2 or not closed_form_start(closed_form_geometry, target, q0, which, lower, upper, continuous, q,
                                                answers):
            for i in range(n):  # no answer within the limits: q0 after all
                q[i] = q0[i]
            project(q, n, lower, upper, continuous, wraps, True, False)


@numba.njit(inline="always")
def inputs_valid(q0, weights, n, m, lower, upper, continuous):
    """q0 finite and within the limits (to 1e-12), every weight finite and >= 0."""
    valid = True
    for i in range(n):
        if not math.isfinite(q0[i]) or (not continuous[i] and (q0[i] < lower[i] - 1e-12 or q0[i] > upper[i] + 1e-12)):
            valid = False
    for r in range(m):
        if not (weights[r] >= 0.0 and math.isfinite(weights[r])):
            valid = False
    return valid


@numba.njit(inline="always")
def finite_start(q0, n, q_out):
    """q_out = q0, with 0 for a joint that is not finite."""
    for i in range(n):
        q_out[i] = q0[i] if math.isfinite(q0[i]) else 0.0
