"""IK by a 1-D search (IK-Geo's method, Elias & Wen, arXiv:2211.05737): arms with two parallel
axes (h2 = +-h3) or two intersecting axes (h5 and h6 meet). Geometry layout: ``search_common``.

One joint x is searched over a turn. For each x the other joints follow from subproblems in up
to four branches, and one scalar equation the subproblems did not use is left as an error e(x);
its zeros are the answers. The turn is sampled at ``g[49]`` points; between neighbouring samples
each branch is matched to the nearest branch of the previous sample (joint distance, so branches
that appear or vanish do not mix up the pairing), and a sign change of e brackets a zero, refined
by the Illinois method (regula falsi) to 1e-13 rad while the branch is followed the same way; two
zeros closer than a step show as a dip of |e| at a sample instead, and the dip's least value
(golden-section search) brackets both. Every
refined answer is checked by its own product-of-exponentials FK (``search_common.ACCEPT``) and
reported with exact 0.0: the solver loop polishes it. Zeros that lie closer than a step where e
does not dip at a sample, or a zero where e only touches 0 (a double root: two answers merging),
can be missed; the sampling density sets how close two zeros may lie and still both be found (docs/design/closed-form-search.md has the measurements).

two_intersecting (axes 5 and 6 meet at c = o5 = o6): x = q4; SP5 puts c at the target's wrist
point with (q1, q2, q3); e = h5 . R04^T R h6 - h5 . h6 (axis 5 must make its fixed angle with 6);
then q5 and q6 by SP1.
two_parallel (h3 = +-h2): x = q1; the target's position along h2 and axis 5's angle to h2 give
(q4, q6) by SP6; q2 + q3 by SP1; e = |planar link vector| - |P2|; then q2 and q5 by SP1.
"""
from __future__ import annotations

import math

import numba

from ikgen.runtime._numba_ext import view2d
from ikgen.runtime.search_common import (
    ACCEPT,
    axis,
    chain_rotate,
    chain_unrotate,
    mat,
    mat_t,
    offset,
    pick_nearest,
    pose_miss,
    samples,
    store_answer,
    target_frame,
    turn_distance,
)
from ikgen.runtime.search_subproblems import add, dot, neg, norm, rot, sp1, sp5, sp6, sub

_NAN4 = (math.nan, math.nan, math.nan, math.nan)


@numba.njit(cache=True)
def _nearest_branch(a, b, c, n, ra, rb, rc):
    """The branch (0..n-1) whose joints (a, b, c) are nearest (ra, rb, rc); -1 when n = 0."""
    best, best_d = -1, math.inf
    for i in range(n):
        d = turn_distance(a[i], ra) + turn_distance(b[i], rb) + turn_distance(c[i], rc)
        if d < best_d:
            best, best_d = i, d
    return best


@numba.njit
def _refine(evaluate, g, R, p16, lo, hi, flo, fhi, ra, rb, rc):
    """The zero of the branch through (ra, rb, rc) (at hi) in [lo, hi], where e changes sign:
    (x, a, b, c, ok)."""
    side = 0
    for _ in range(80):
        x = (lo * fhi - hi * flo) / (fhi - flo)
        if not (lo < x < hi) and not (hi < x < lo):
            x = 0.5 * (lo + hi)
        a, b, c, e, n = evaluate(g, R, p16, x)
        j = _nearest_branch(a, b, c, n, ra, rb, rc)
        if j < 0:
            return x, ra, rb, rc, False
        f = e[j]
        ra, rb, rc = a[j], b[j], c[j]
        if f == 0.0 or abs(hi - lo) < 1e-13:
            return x, ra, rb, rc, True
        if (f < 0.0) == (fhi < 0.0):
            hi, fhi = x, f
            if side == 1:
                flo *= 0.5
            side = 1
        else:
            lo, flo = x, f
            if side == -1:
                fhi *= 0.5
            side = -1
    return x, ra, rb, rc, True


@numba.njit
def _zeros_between(evaluate, finish, g, R, p16, x0, a0, b0, c0, e0, n0, x1, a1, b1, c1, e1, n1, q_out, exact_out,
                   count):
    """Store the zeros of the branches of x1 that change sign from their nearest branch of x0."""
    for i in range(n1):
        j = _nearest_branch(a0, b0, c0, n0, a1[i], b1[i], c1[i])
        if j < 0 or not (e1[i] == 0.0 or (e1[i] < 0.0) != (e0[j] < 0.0)):
            continue
        xr, ra, rb, rc, ok = _refine(evaluate, g, R, p16, x0, x1, e0[j], e1[i], a1[i], b1[i], c1[i])
        if not ok:
            continue
        q1, q2, q3, q4, q5, q6 = finish(g, R, p16, xr, ra, rb, rc)
        if pose_miss(g, R, p16, q1, q2, q3, q4, q5, q6) < ACCEPT:
            count = store_answer(q_out, exact_out, count, q1, q2, q3, q4, q5, q6)
    return count


@numba.njit
def _dip(evaluate, g, R, p16, lo, hi, sign, ra, rb, rc):
    """The least sign * e on the branch through (ra, rb, rc) in [lo, hi] by golden-section search:
    (x, e, a, b, c, ok)."""
    inv_phi = 0.6180339887498949
    x1 = hi - inv_phi * (hi - lo)
    x2 = lo + inv_phi * (hi - lo)
    f1 = f2 = math.inf
    a1 = b1 = c1 = a2 = b2 = c2 = math.nan
    for _ in range(28):
        if f1 == math.inf:
            a, b, c, e, n = evaluate(g, R, p16, x1)
            j = _nearest_branch(a, b, c, n, ra, rb, rc)
            if j < 0:
                return x1, 0.0, ra, rb, rc, False
            f1, a1, b1, c1 = sign * e[j], a[j], b[j], c[j]
        if f2 == math.inf:
            a, b, c, e, n = evaluate(g, R, p16, x2)
            j = _nearest_branch(a, b, c, n, ra, rb, rc)
            if j < 0:
                return x2, 0.0, ra, rb, rc, False
            f2, a2, b2, c2 = sign * e[j], a[j], b[j], c[j]
        if f1 < 0.0:
            return x1, sign * f1, a1, b1, c1, True
        if f2 < 0.0:
            return x2, sign * f2, a2, b2, c2, True
        if f1 < f2:
            hi, x2, f2, a2, b2, c2 = x2, x1, f1, a1, b1, c1
            x1, f1 = hi - inv_phi * (hi - lo), math.inf
            ra, rb, rc = a2, b2, c2
        else:
            lo, x1, f1, a1, b1, c1 = x1, x2, f2, a2, b2, c2
            x2, f2 = lo + inv_phi * (hi - lo), math.inf
            ra, rb, rc = a1, b1, c1
    return x1, sign * f1, a1, b1, c1, False


@numba.njit
def _close_pairs(evaluate, finish, g, R, p16, x0, a0, b0, c0, e0, n0, x1, a1, b1, c1, e1, n1, x2, a2, b2, c2, e2,
                 n2, q_out, exact_out, count):
    """Two zeros closer than the sampling step show no sign change: e keeps its sign at three
    neighbouring samples but dips toward 0 at the middle one. Where the parabola through the three
    values reaches (near) 0, the dip's least value is searched, and a sign change there brackets
    both zeros."""
    for i in range(n2):
        j = _nearest_branch(a1, b1, c1, n1, a2[i], b2[i], c2[i])
        if j < 0:
            continue
        k = _nearest_branch(a0, b0, c0, n0, a1[j], b1[j], c1[j])
        if k < 0:
            continue
        f0, f1, f2 = e0[k], e1[j], e2[i]
        if not ((f0 > 0.0 and f1 > 0.0 and f2 > 0.0) or (f0 < 0.0 and f1 < 0.0 and f2 < 0.0)):
            continue
        if not (abs(f1) < abs(f0) and abs(f1) < abs(f2)):
            continue
        sign = 1.0 if f1 > 0.0 else -1.0
        curve = f2 - 2.0 * f1 + f0
        vertex = f1 - (f2 - f0) ** 2 / (8.0 * curve) if curve != 0.0 else f1
        if sign * vertex > 0.25 * abs(f1):
            continue  # the dip stays well away from 0
        xm, em, am, bm, cm, ok = _dip(evaluate, g, R, p16, x0, x2, sign, a1[j], b1[j], c1[j])
        if not ok:
            continue
        for lo, flo in ((x0, f0), (x2, f2)):
            xr, ra, rb, rc, good = _refine(evaluate, g, R, p16, lo, xm, flo, em, am, bm, cm)
            if not good:
                continue
            q1, q2, q3, q4, q5, q6 = finish(g, R, p16, xr, ra, rb, rc)
            if pose_miss(g, R, p16, q1, q2, q3, q4, q5, q6) < ACCEPT:
                count = store_answer(q_out, exact_out, count, q1, q2, q3, q4, q5, q6)
    return count


@numba.njit
def _edge(evaluate, g, R, p16, x_more, n_more, x_less):
    """The x next to where branches vanish, between x_more (n_more branches) and x_less (fewer),
    on x_more's side, by bisection to 1e-12 rad."""
    for _ in range(45):
        mid = 0.5 * (x_more + x_less)
        if evaluate(g, R, p16, mid)[4] >= n_more:
            x_more = mid
        else:
            x_less = mid
        if abs(x_more - x_less) < 1e-12:
            break
    return x_more


@numba.njit
def _search_1d(evaluate, finish, g, target, q_out, exact_out):
    """Every zero of e over one turn of the searched joint, as answers in q_out: the count.

    Between two samples the zeros are bracketed branch by branch. Where branches vanish (a pair of
    subproblem answers merges at the edge of the reachable range), the two form one curve that
    turns back at the edge, and its zero may lie between the last sample and the edge: the edge
    is found by bisection and each branch of the last sample is bracketed against the edge (where
    the merging pair has one error value, so either of the two is the right partner). A dip of |e|
    next to an edge takes the edge as its outer point."""
    R, p16 = target_frame(g, target)
    n_samples = samples(g)
    count = 0
    pa, pb, pc, pe, pn = _NAN4, _NAN4, _NAN4, _NAN4, 0
    ppa, ppb, ppc, ppe, ppn = _NAN4, _NAN4, _NAN4, _NAN4, 0
    x_prev = x_pp = -math.pi
    for k in range(n_samples + 2):
        x = -math.pi + 2.0 * math.pi * k / n_samples
        a, b, c, e, n = evaluate(g, R, p16, x)
        if k >= 2:
            count = _close_pairs(evaluate, finish, g, R, p16, x_pp, ppa, ppb, ppc, ppe, ppn, x_prev, pa, pb, pc, pe,
                                 pn, x, a, b, c, e, n, q_out, exact_out, count)
        if k == n_samples + 1:
            break  # one sample past the turn: only for the dip around x = pi
        count = _zeros_between(evaluate, finish, g, R, p16, x_prev, pa, pb, pc, pe, pn, x, a, b, c, e, n,
                               q_out, exact_out, count)
        if k > 0 and n != pn:
            if pn > n:
                xe = _edge(evaluate, g, R, p16, x_prev, pn, x)
                ea, eb, ec, ee, en = evaluate(g, R, p16, xe)
                count = _zeros_between(evaluate, finish, g, R, p16, xe, ea, eb, ec, ee, en, x_prev, pa, pb, pc,
                                       pe, pn, q_out, exact_out, count)
                if k >= 2:  # a dip just before the edge: the edge is its third point
                    count = _close_pairs(evaluate, finish, g, R, p16, x_pp, ppa, ppb, ppc, ppe, ppn, x_prev, pa, pb,
                                         pc, pe, pn, xe, ea, eb, ec, ee, en, q_out, exact_out, count)
            else:
                xe = _edge(evaluate, g, R, p16, x, n, x_prev)
                ea, eb, ec, ee, en = evaluate(g, R, p16, xe)
                count = _zeros_between(evaluate, finish, g, R, p16, xe, ea, eb, ec, ee, en, x, a, b, c, e, n,
                                       q_out, exact_out, count)
                # a dip just after the edge: the edge is its first point (the next sample's test)
                ppa, ppb, ppc, ppe, ppn = ea, eb, ec, ee, en
                x_pp = xe
                pa, pb, pc, pe, pn = a, b, c, e, n
                x_prev = x
                continue
        ppa, ppb, ppc, ppe, ppn = pa, pb, pc, pe, pn
        pa, pb, pc, pe, pn = a, b, c, e, n
        x_pp, x_prev = x_prev, x
    return count


# ---------------------------------------------------------------- two intersecting (h5, h6 meet)

@numba.njit(cache=True)
def _intersecting_error(g, R, p16, q4):
    """(q1s, q2s, q3s, e, count) at q4: SP5 for the wrist point, e per branch."""
    h1, h2, h3, h4, h5, h6 = axis(g, 0), axis(g, 1), axis(g, 2), axis(g, 3), axis(g, 4), axis(g, 5)
    p35 = add(offset(g, 3), rot(h4, q4, offset(g, 4)))
    t1, t2, t3, n = sp5(neg(offset(g, 1)), p16, offset(g, 2), p35, neg(h1), h2, h3)
    Rh6 = mat(R, h6)
    base = dot(h5, h6)
    e0, e1, e2, e3 = math.nan, math.nan, math.nan, math.nan
    for i in range(n):
        w = chain_unrotate(g, t1[i], t2[i], t3[i], q4, 0.0, 0.0, 4, Rh6)
        ei = dot(h5, w) - base
        if i == 0:
            e0 = ei
        elif i == 1:
            e1 = ei
        elif i == 2:
            e2 = ei
        else:
            e3 = ei
    return t1, t2, t3, (e0, e1, e2, e3), n


@numba.njit(cache=True)
def _intersecting_finish(g, R, p16, q4, q1, q2, q3):
    h5, h6 = axis(g, 4), axis(g, 5)
    w = chain_unrotate(g, q1, q2, q3, q4, 0.0, 0.0, 4, mat(R, h6))
    q5 = sp1(h6, w, h5)
    q6 = sp1(h5, mat_t(R, chain_rotate(g, q1, q2, q3, q4, 0.0, 0.0, 4, h5)), neg(h6))
    return q1, q2, q3, q4, q5, q6


@numba.njit  # not cached: it passes kernels to _search_1d as values (numba cannot cache that)
def two_intersecting_all(g, target, q_out, exact_out):
    """Every answer found for target ((4, 4) T_base_tool) of an arm whose axes 5 and 6 meet, into
    q_out (float64[16, 6], angles in (-pi, pi]) with exact_out[k] = 0.0 (search answers, to be
    polished); returns the count."""
    return _search_1d(_intersecting_error, _intersecting_finish, g, target, q_out, exact_out)


@numba.njit  # not cached: it passes kernels to _search_1d as values (numba cannot cache that)
def two_intersecting_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """The answer nearest q0 within the limits into q (False when none); work: float64[>= 112]."""
    q_all = view2d(work, 0, 16, 6)
    count = two_intersecting_all(g, target, q_all, work[96:112])
    return pick_nearest(q_all, count, q0, lower, upper, continuous, q)


# ---------------------------------------------------------------- two parallel (h2, h3)

@numba.njit(cache=True)
def _parallel_link(g, R, p16, q1, q4, q6):
    """(q2 + q3 along h2, the vector joint 2 must turn P2 onto)."""
    h1, h2, h4, h5, h6 = axis(g, 0), axis(g, 1), axis(g, 3), axis(g, 4), axis(g, 5)
    v5 = rot(h1, -q1, mat(R, rot(h6, -q6, h5)))  # R01^T R R56^T h5 = R13 R34 h5
    t23 = sp1(rot(h4, q4, h5), v5, h2)
    tail = rot(h1, -q1, mat(R, rot(h6, -q6, offset(g, 5))))
    link = sub(sub(sub(sub(rot(h1, -q1, p16), offset(g, 1)), rot(h2, t23, offset(g, 3))),
                   rot(h2, t23, rot(h4, q4, offset(g, 4)))), tail)
    return t23, link


@numba.njit(cache=True)
def _parallel_error(g, R, p16, q1):
    """(q4s, q6s, q23s, e, count) at q1: SP6 for (q6, q4), e per branch."""
    h1, h2, h4, h5, h6 = axis(g, 0), axis(g, 1), axis(g, 3), axis(g, 4), axis(g, 5)
    hp = mat_t(R, rot(h1, q1, h2))  # R^T R01 h2
    r = sub(sub(sub(rot(h1, -q1, p16), offset(g, 1)), offset(g, 2)), offset(g, 3))
    t6, t4, n = sp6(hp, h2, hp, h2, neg(h6), h4, neg(h6), h4, offset(g, 5), offset(g, 4), h5, neg(h5),
                    dot(h2, r), 0.0)
    p2 = norm(offset(g, 2))
    e0, e1, e2, e3 = math.nan, math.nan, math.nan, math.nan
    s0, s1, s2, s3 = math.nan, math.nan, math.nan, math.nan
    for i in range(n):
        t23, link = _parallel_link(g, R, p16, q1, t4[i], t6[i])
        ei = norm(link) - p2
        if i == 0:
            e0, s0 = ei, t23
        elif i == 1:
            e1, s1 = ei, t23
        elif i == 2:
            e2, s2 = ei, t23
        else:
            e3, s3 = ei, t23
    return t4, t6, (s0, s1, s2, s3), (e0, e1, e2, e3), n


@numba.njit(cache=True)
def _parallel_finish(g, R, p16, q1, q4, q6, t23_):
    h1, h2, h4, h5, h6 = axis(g, 0), axis(g, 1), axis(g, 3), axis(g, 4), axis(g, 5)
    t23, link = _parallel_link(g, R, p16, q1, q4, q6)
    q2 = sp1(offset(g, 2), link, h2)
    q3 = g[48] * (t23 - q2)
    q5 = sp1(rot(h4, -q4, h2), rot(h6, q6, mat_t(R, rot(h1, q1, h2))), neg(h5))
    return q1, q2, q3, q4, q5, q6


@numba.njit  # not cached: it passes kernels to _search_1d as values (numba cannot cache that)
def two_parallel_all(g, target, q_out, exact_out):
    """Every answer found for target ((4, 4) T_base_tool) of an arm whose axes 2 and 3 are
    parallel, into q_out (float64[16, 6], angles in (-pi, pi]) with exact_out[k] = 0.0 (search
    answers, to be polished); returns the count."""
    return _search_1d(_parallel_error, _parallel_finish, g, target, q_out, exact_out)


@numba.njit  # not cached: it passes kernels to _search_1d as values (numba cannot cache that)
def two_parallel_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """The answer nearest q0 within the limits into q (False when none); work: float64[>= 112]."""
    q_all = view2d(work, 0, 16, 6)
    count = two_parallel_all(g, target, q_all, work[96:112])
    return pick_nearest(q_all, count, q0, lower, upper, continuous, q)
