"""IK of a general 6R arm (no two axes parallel or meeting where it would help) by a 2-D search
over (q1, q2), IK-Geo's decomposition (Elias & Wen, arXiv:2211.05737). Geometry layout:
``search_common``.

For each (q1, q2), SP5 places the point o6 (which joint 6 does not move) with (q3, q4, q5), in up
to four branches; what is left is axis 6's direction: w = R05^T R h6 must equal h6, two
equations e = (n1 . w, n2 . w) for unit normals n1, n2 of h6 (with h6 . w > 0: w = -h6 is no
answer). Their common zeros are the answers.

The torus of (q1, q2) is sampled on a grid of ``g[49]`` x ``g[49]`` points, row by row (two rows
kept in a work buffer, float64[work_size(g)], with a 6 x 6 system). In each grid cell, every branch of one corner is
matched to the nearest branch (joint distance) of the other three corners; where both components
of e take both signs over the corners, Newton's method on (q1, q2) (finite-difference Jacobian,
the branch followed by joint distance) refines the candidate until its step is below 1e-11, and an answer whose
product-of-exponentials FK meets the target (``search_common.ACCEPT``) is stored with exact 0.0
(the solver loop polishes it). Where the branch turns too fast to follow across a cell (near the
edge of SP5's reach), Newton's method on all six joints from the cell's corner takes over. Cost grows with the square of the sampling density; answers whose
(q1, q2) lie closer than about a cell, or on a cell whose corners lack a branch (near the edge of
SP5's reachable set), can be missed (docs/design/closed-form-search.md has the measurements).
"""
from __future__ import annotations

import math

import numba
import numpy as np

from ikgen.runtime._numba_ext import view2d
from ikgen.runtime.search_common import (
    ACCEPT,
    axis,
    chain_unrotate,
    mat,
    newton_pose,
    offset,
    pick_nearest,
    pose_miss,
    samples,
    store_answer,
    target_frame,
    turn_distance,
)
from ikgen.runtime.search_subproblems import cross, dot, neg, norm, rot, scale, sp1, sp5, sub

_STRIDE = 21  # per grid point: 4 branches x (q3, q4, q5, e1, e2), then the branch count


def work_size(g):
    """float64 entries of general_6r_search's work buffer for geometry g: two grid rows."""
    n = max(8, int(g[49]))
    return 2 * (n + 1) * _STRIDE + 42


@numba.njit(cache=True)
def _normals(h):
    """Two unit vectors normal to h and to each other."""
    e = (1.0, 0.0, 0.0) if abs(h[0]) < 0.6 else (0.0, 1.0, 0.0)
    n1 = cross(h, e)
    n1 = scale(1.0 / norm(n1), n1)
    return n1, cross(h, n1)


@numba.njit(cache=True)
def _evaluate(g, R, p16, n1, n2, q1, q2):
    """(q3s, q4s, q5s, e1s, e2s, count) at (q1, q2): SP5 for o6, e per branch (NaN where w points
    away from h6)."""
    h1, h2, h3, h4, h5, h6 = axis(g, 0), axis(g, 1), axis(g, 2), axis(g, 3), axis(g, 4), axis(g, 5)
    p63 = sub(rot(h2, -q2, sub(rot(h1, -q1, p16), offset(g, 1))), offset(g, 2))
    t3, t4, t5, n = sp5(neg(offset(g, 3)), p63, offset(g, 4), offset(g, 5), neg(h3), h4, h5)
    Rh6 = mat(R, h6)
    a0, a1, a2, a3 = math.nan, math.nan, math.nan, math.nan
    b0, b1, b2, b3 = math.nan, math.nan, math.nan, math.nan
    for i in range(n):
        w = chain_unrotate(g, q1, q2, t3[i], t4[i], t5[i], 0.0, 5, Rh6)
        ea, eb = (dot(n1, w), dot(n2, w)) if dot(h6, w) > 0.0 else (math.nan, math.nan)
        if i == 0:
            a0, b0 = ea, eb
        elif i == 1:
            a1, b1 = ea, eb
        elif i == 2:
            a2, b2 = ea, eb
        else:
            a3, b3 = ea, eb
    return t3, t4, t5, (a0, a1, a2, a3), (b0, b1, b2, b3), n


@numba.njit(cache=True)
def _nearest(row, o, ra, rb, rc):
    """The branch at row[o:o + _STRIDE] nearest (ra, rb, rc), -1 when it has none."""
    best, best_d = -1, math.inf
    for i in range(int(row[o + 20])):
        d = (turn_distance(row[o + 5 * i], ra) + turn_distance(row[o + 5 * i + 1], rb)
             + turn_distance(row[o + 5 * i + 2], rc))
        if d < best_d:
            best, best_d = i, d
    return best


@numba.njit(cache=True)
def _branch_error(g, R, p16, n1, n2, q1, q2, ra, rb, rc):
    """(e1, e2, q3, q4, q5, ok) of the branch at (q1, q2) nearest (ra, rb, rc)."""
    t3, t4, t5, e1, e2, n = _evaluate(g, R, p16, n1, n2, q1, q2)
    best, best_d = -1, math.inf
    for i in range(n):
        d = turn_distance(t3[i], ra) + turn_distance(t4[i], rb) + turn_distance(t5[i], rc)
        if d < best_d:
            best, best_d = i, d
    if best < 0 or e1[best] != e1[best]:
        return 0.0, 0.0, ra, rb, rc, False
    return e1[best], e2[best], t3[best], t4[best], t5[best], True


@numba.njit(cache=True)
def _newton(g, R, p16, n1, n2, q1, q2, ra, rb, rc, cell):
    """Newton's method on (q1, q2) from a grid corner: (q1, q2, q3, q4, q5, ok)."""
    step = 1e-7
    for _ in range(25):
        f1, f2, ra, rb, rc, ok = _branch_error(g, R, p16, n1, n2, q1, q2, ra, rb, rc)
        if not ok:
            return q1, q2, ra, rb, rc, False
        if abs(f1) + abs(f2) < 1e-14:
            return q1, q2, ra, rb, rc, True
        a1, a2, _, _, _, oka = _branch_error(g, R, p16, n1, n2, q1 + step, q2, ra, rb, rc)
        b1, b2, _, _, _, okb = _branch_error(g, R, p16, n1, n2, q1, q2 + step, ra, rb, rc)
        if not (oka and okb):
            return q1, q2, ra, rb, rc, False
        j11, j21, j12, j22 = (a1 - f1) / step, (a2 - f2) / step, (b1 - f1) / step, (b2 - f2) / step
        det = j11 * j22 - j12 * j21
        if det == 0.0:
            return q1, q2, ra, rb, rc, False
        d1 = -(j22 * f1 - j12 * f2) / det
        d2 = -(-j21 * f1 + j11 * f2) / det
        size = math.sqrt(d1 * d1 + d2 * d2)
        if size > 2.0 * cell:  # left the cell's neighbourhood: another cell's answer, or none
            return q1, q2, ra, rb, rc, False
        q1, q2 = q1 + d1, q2 + d2
        if size < 1e-11:  # converged to SP5's rounding level (|e| ~ 1e-11 at worst): FK decides
            return q1, q2, ra, rb, rc, abs(f1) + abs(f2) < 1e-8
    f1, f2, ra, rb, rc, ok = _branch_error(g, R, p16, n1, n2, q1, q2, ra, rb, rc)
    return q1, q2, ra, rb, rc, ok and abs(f1) + abs(f2) < 1e-8


@numba.njit(cache=True)
def _fill_row(g, R, p16, n1, n2, row, base, q1, n_samples):
    for j in range(n_samples + 1):
        t3, t4, t5, e1, e2, n = _evaluate(g, R, p16, n1, n2, q1, -math.pi + 2.0 * math.pi * j / n_samples)
        o = base + j * _STRIDE
        for i in range(4):
            row[o + 5 * i], row[o + 5 * i + 1], row[o + 5 * i + 2] = t3[i], t4[i], t5[i]
            row[o + 5 * i + 3], row[o + 5 * i + 4] = e1[i], e2[i]
        row[o + 20] = n


@numba.njit(cache=True)
def general_6r_search(g, target, q_out, exact_out, work):
    """general_6r_all with the caller's work buffer (float64[work_size(g)]): allocation-free."""
    R, p16 = target_frame(g, target)
    n_samples = samples(g)
    n1, n2 = _normals(axis(g, 5))
    cell = 2.0 * math.pi / n_samples
    width = (n_samples + 1) * _STRIDE
    count = 0
    for i in range(n_samples + 1):
        q1 = -math.pi + cell * i
        cur, prev = (i % 2) * width, ((i + 1) % 2) * width
        _fill_row(g, R, p16, n1, n2, work, cur, q1, n_samples)
        if i == 0:
            continue
        for j in range(1, n_samples + 1):
            o = cur + j * _STRIDE
            corners = (o, o - _STRIDE, prev + j * _STRIDE, prev + (j - 1) * _STRIDE)
            for b in range(int(work[o + 20])):
                ra, rb, rc = work[o + 5 * b], work[o + 5 * b + 1], work[o + 5 * b + 2]
                lo1, hi1, lo2, hi2 = math.inf, -math.inf, math.inf, -math.inf
                best, best_e = 0, math.inf
                present = 0
                for k in range(4):
                    m = _nearest(work, corners[k], ra, rb, rc)
                    if m < 0 or work[corners[k] + 5 * m + 3] != work[corners[k] + 5 * m + 3]:
                        continue  # near the edge of SP5's reach: judge by the corners that have it
                    present += 1
                    v1, v2 = work[corners[k] + 5 * m + 3], work[corners[k] + 5 * m + 4]
                    lo1, hi1, lo2, hi2 = min(lo1, v1), max(hi1, v1), min(lo2, v2), max(hi2, v2)
                    if abs(v1) + abs(v2) < best_e:
                        best, best_e = k, abs(v1) + abs(v2)
                if present < 2 or not (lo1 <= 0.0 <= hi1 and lo2 <= 0.0 <= hi2):
                    continue
                # start from the corner where |e| is least
                x1 = q1 - (cell if best >= 2 else 0.0)
                x2 = -math.pi + cell * (j - (1 if best % 2 == 1 else 0))
                m = _nearest(work, corners[best], ra, rb, rc)
                s3, s4, s5 = work[corners[best] + 5 * m], work[corners[best] + 5 * m + 1], work[corners[best] + 5 * m + 2]
                y1, y2, t3, t4, t5, ok = _newton(g, R, p16, n1, n2, x1, x2, s3, s4, s5, cell)
                if ok:
                    q6 = sp1(n1, chain_unrotate(g, y1, y2, t3, t4, t5, 0.0, 5, mat(R, n1)), axis(g, 5))
                    ok = pose_miss(g, R, p16, y1, y2, t3, t4, t5, q6) < ACCEPT
                if not ok:
                    # the branch turns too fast across the cell to follow (near the edge of SP5's
                    # reach): Newton on all six joints from the corner instead
                    q6 = sp1(n1, chain_unrotate(g, x1, x2, s3, s4, s5, 0.0, 5, mat(R, n1)), axis(g, 5))
                    qn, miss = newton_pose(g, R, p16, (x1, x2, s3, s4, s5, q6), work, 2 * width, 12)
                    if miss >= ACCEPT:
                        continue
                    y1, y2, t3, t4, t5, q6 = qn
                count = store_answer(q_out, exact_out, count, y1, y2, t3, t4, t5, q6)
    return count


@numba.njit(cache=True)
def general_6r_all(g, target, q_out, exact_out):
    """Every answer found for target ((4, 4) T_base_tool) of a general 6R arm, into q_out
    (float64[16, 6], angles in (-pi, pi]) with exact_out[k] = 0.0 (search answers, to be
    polished); returns the count. Allocates its grid rows (float64[work_size(g)]) once per call;
    general_6r_search takes them from the caller instead."""
    n = max(8, int(g[49]))
    work = np.empty(2 * (n + 1) * _STRIDE + 42)
    return general_6r_search(g, target, q_out, exact_out, work)


@numba.njit(cache=True)
def general_6r_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """The answer nearest q0 within the limits into q (False when none); work: float64[>= 112]."""
    q_all = view2d(work, 0, 16, 6)
    count = general_6r_all(g, target, q_all, work[96:112])
    return pick_nearest(q_all, count, q0, lower, upper, continuous, q)
