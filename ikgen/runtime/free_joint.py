"""The free-joint closed form: a 7-joint arm with one joint locked at v solved by the closed form
of the 6-joint chain that remains (``analysis/free_joint.py`` classifies it at build time).

Joint k locked at v: T(q) = e1 ... ek(v) ... e7 M. The joints before k keep their axes and points
at q = 0, the joints after k are moved by ek(v) (h' = Rk(v) h, o' = ek(v)(o)), and the tool pose at
zero becomes M' = ek(v) M. The family is fixed at build time, its geometry depends on v: each call
packs it here (``family_geometry.pack_geometry``'s spherical layout, ported), solves the 6-joint
chain with the family's ``spherical._all`` (variant and mirrored flag as run-time values, so one
compiled solver serves every family) and puts v back at index k. The family's conditions that
relate a joint before k to one after k depend on v; ``locked_geometry`` tests them all at v, and a
value where they fail (e.g. two axes lined up) is reported, never trusted: every answer is still
confirmed by the loop's FK, and the set is then not called complete.

A module with lockable joints carries FREE_JOINT_GEOMETRY (float64[layout.free_geometry_size(n)]):
    kinds (n)       the family code of the chain with joint i locked (layout.FREE_KINDS; -1 none)
    prismatic (n)   1.0 for a prismatic joint
    axes (3 n), points (3 n)   h_i and o_i at q = 0 (product-of-exponentials form, base frame)
    M (16)          T_base_tool(0), row-major
    start joint     the joint whose value at q0 a plain solve's closed-form start keeps (-1: none)
    reach           the length scale of the family tests (family_geometry.MEET_TOL is relative to it)

The entry points:
    free_joint_seed(g, target, q0, locked, lower, upper, continuous, q, work) -> bool
        the loop's closed-form start (family_solvers' contract): the answer nearest q0 within the
        limits with joint ``locked`` at q[locked] (the loop has applied the lock); locked = -1 (no
        lock): at q[start joint], or no start when there is none. work: float64[CLOSED_FORM_WORK]
    free_all(g, target, raw_q, raw_exact) -> int
        ik_all's raw answers: g = (FREE_JOINT_GEOMETRY, buf), buf float64[layout.FREE_BUFFER] with
        buf[0] = k, buf[1] = v in, buf[2] = 1.0 out when the family holds at v (else 0.0);
        raw_q float64[MAX, 3 n]: the angles with v at column k, then the cosines and sines (the
        family's, cos v and sin v at column k; all_solutions_core's raw_q)
"""
from __future__ import annotations

import math

import numba

from ikgen.runtime._numba_ext import view2d
from ikgen.runtime.closed_form_pick import nearest_turn
from ikgen.runtime.family_geometry import (  # the build's family tests'
    GENERIC_TOL,
    MEET_TOL,
    PARALLEL_TOL,
)
from ikgen.runtime.layout import CLOSED_FORM_MAX_ANSWERS, SPHERICAL_SIZE
from ikgen.runtime.spherical import (
    GENERAL,
    TWO_INTERSECTING,
    TWO_INTERSECTING_PRISMATIC,
    TWO_PARALLEL,
    _all,
)
from ikgen.runtime.subproblems import add, cross, dot, rot, scale, sub, vec

_CHAIN = 48  # the 6-joint chain in scratch: axes (18), points (18), R_M row-major (9), p_M (3)


@numba.njit(cache=True)
def _norm(a):
    return math.sqrt(dot(a, a))


@numba.njit(cache=True)
def _meeting_point(o1, h1, o2, h2):
    """Midway between the nearest points of two non-parallel lines (family_geometry.meeting_point)."""
    d = sub(o2, o1)
    a, b, c = dot(h1, h1), -dot(h1, h2), dot(h2, h2)
    r1, r2 = dot(h1, d), -dot(h2, d)
    det = a * c - b * b
    s = (r1 * c - b * r2) / det
    t = (a * r2 - b * r1) / det
    return scale(0.5, add(add(o1, scale(s, h1)), add(o2, scale(t, h2))))


@numba.njit(cache=True)
def _unit_normal(h):
    """A unit vector normal to h, from the base axis least aligned with h (family_geometry.unit_normal)."""
    ax, ay, az = abs(h[0]), abs(h[1]), abs(h[2])
    if ax <= ay and ax <= az:
        e = (1.0, 0.0, 0.0)
    elif ay <= az:
        e = (0.0, 1.0, 0.0)
    else:
        e = (0.0, 0.0, 1.0)
    x = cross(h, e)
    return scale(1.0 / _norm(x), x)


@numba.njit(cache=True)
def _meet(o1, h1, o2, h2, reach):
    n = cross(h1, h2)
    norm = _norm(n)
    if norm <= GENERIC_TOL:
        return False
    return abs(dot(sub(o2, o1), n)) / norm <= MEET_TOL * reach


@numba.njit(cache=True)
def _family_holds(c, variant, prismatic, reach):
    """families.EXACT_FAMILIES' test of the spherical ``variant`` on the chain in c (layout _CHAIN);
    prismatic: bit i set for a prismatic joint i."""
    h1, h2, h3, h4, h5, h6 = vec(c, 0), vec(c, 3), vec(c, 6), vec(c, 9), vec(c, 12), vec(c, 15)
    o1, o2, o3, o4, o5, o6 = vec(c, 18), vec(c, 21), vec(c, 24), vec(c, 27), vec(c, 30), vec(c, 33)
    if not (_meet(o4, h4, o5, h5, reach) and _norm(cross(h5, h6)) > GENERIC_TOL):
        return False
    n = cross(h4, h5)
    w = add(o4, scale(dot(cross(sub(o5, o4), h5), n) / dot(n, n), h4))  # the wrist centre, on line 4
    if _norm(cross(sub(w, o6), h6)) > MEET_TOL * reach:
        return False
    if variant == TWO_INTERSECTING_PRISMATIC:
        return prismatic == (1 << 2) and _meet(o1, h1, o2, h2, reach)
    if prismatic != 0:
        return False
    if variant == TWO_PARALLEL:
        return _norm(cross(h2, h3)) < PARALLEL_TOL and _norm(cross(h1, h2)) > GENERIC_TOL
    if variant == TWO_INTERSECTING:
        if not (_meet(o1, h1, o2, h2, reach) and _norm(cross(h2, h3)) > GENERIC_TOL):
            return False
        p12 = _meeting_point(o1, h1, o2, h2)
        return _norm(cross(sub(p12, o3), h3)) > GENERIC_TOL * reach
    return variant == GENERAL and _norm(cross(h1, h2)) > GENERIC_TOL and _norm(cross(h2, h3)) > GENERIC_TOL


@numba.njit(cache=True)
def _put(a, i, v):
    a[i], a[i + 1], a[i + 2] = v[0], v[1], v[2]


@numba.njit(cache=True)
def locked_geometry(fg, n, k, v, out, scratch):
    """Pack the spherical geometry (float64[SPHERICAL_SIZE] into out) of the chain with joint k
    locked at v; scratch: float64[>= 2 * 48]. Returns (family code, the family holds at v); code
    -1 (out untouched) when joint k has no family."""
    code = int(fg[k]) if 0 <= k < n else -1
    if code < 0:
        return -1, False
    variant, mirrored = code % 4, code >= 4
    ax, pt, mo = 2 * n, 5 * n, 8 * n
    hk, ok = vec(fg, ax + 3 * k), vec(fg, pt + 3 * k)
    slide = fg[n + k] > 0.0
    c, s = math.cos(v), math.sin(v)
    chain = scratch[0:_CHAIN]
    prismatic = 0
    j = 0
    for i in range(n):
        if i == k:
            continue
        h, o = vec(fg, ax + 3 * i), vec(fg, pt + 3 * i)
        if i > k:
            if slide:
                o = add(o, scale(v, hk))
            else:
                h = rot(hk, c, s, h)
                o = add(ok, rot(hk, c, s, sub(o, ok)))
        _put(chain, 3 * j, h)
        _put(chain, 18 + 3 * j, o)
        if fg[n + i] > 0.0:
            prismatic |= 1 << j
        j += 1
    p = (fg[mo + 3], fg[mo + 7], fg[mo + 11])
    p = add(p, scale(v, hk)) if slide else add(ok, rot(hk, c, s, sub(p, ok)))
    _put(chain, 45, p)
    for col in range(3):  # R' = Rk(v) R_M, column by column
        r = (fg[mo + col], fg[mo + 4 + col], fg[mo + 8 + col])
        if not slide:
            r = rot(hk, c, s, r)
        chain[36 + col], chain[39 + col], chain[42 + col] = r[0], r[1], r[2]
    if mirrored:  # the chain read from the tool (family_geometry.mirror_chain): joints 6..1
        flip = scratch[_CHAIN:2 * _CHAIN]
        # R^T y = (k0 . y, k1 . y, k2 . y) with k_j the columns of R (R^T's rows)
        k0 = (chain[36], chain[39], chain[42])
        k1 = (chain[37], chain[40], chain[43])
        k2 = (chain[38], chain[41], chain[44])
        for jj in range(6):
            h, o = vec(chain, 3 * (5 - jj)), sub(vec(chain, 18 + 3 * (5 - jj)), p)
            _put(flip, 3 * jj, (-dot(k0, h), -dot(k1, h), -dot(k2, h)))
            _put(flip, 18 + 3 * jj, (dot(k0, o), dot(k1, o), dot(k2, o)))
        _put(flip, 36, k0)  # R^T row-major: its rows are R's columns
        _put(flip, 39, k1)
        _put(flip, 42, k2)
        _put(flip, 45, (-dot(k0, p), -dot(k1, p), -dot(k2, p)))
        mask = 0
        for jj in range(6):
            if (prismatic >> (5 - jj)) & 1:
                mask |= 1 << jj
        prismatic = mask
        chain = flip
    holds = _family_holds(chain, variant, prismatic, fg[mo + 17])
    for i in range(18):
        out[i] = chain[i]
    for i in range(9):
        out[18 + i] = chain[18 + i]
    h4, h5 = vec(chain, 9), vec(chain, 12)
    o4, o5 = vec(chain, 27), vec(chain, 30)
    centre = _meeting_point(o4, h4, o5, h5) if _norm(cross(h4, h5)) > 0.0 else o4
    _put(out, 27, centre)
    _put(out, 30, sub(vec(chain, 45), centre))
    for i in range(9):
        out[33 + i] = chain[36 + i]
    _put(out, 42, _unit_normal(h4))
    h1, h2 = vec(chain, 0), vec(chain, 3)
    p12 = (0.0, 0.0, 0.0)
    if _norm(cross(h1, h2)) > 1e-6:
        p12 = _meeting_point(vec(chain, 18), h1, vec(chain, 21), h2)
    _put(out, 45, p12)
    return code, holds


@numba.njit(cache=True)
def _solve_locked(fg, n, k, v, target, geometry, scratch, q6, exact6):
    """The 6-joint chain's raw answers (into q6 (MAX, 6), exact6): (count, the family holds)."""
    code, holds = locked_geometry(fg, n, k, v, geometry, scratch)
    if code < 0:
        return 0, False
    count = _all(geometry, numba.int64(code % 4), code >= 4, target, q6, exact6)
    return min(count, CLOSED_FORM_MAX_ANSWERS), holds


@numba.njit(cache=True)
def free_joint_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """The loop's closed-form start (module docstring): into q the answer nearest q0 within the
    limits, exact answers first, with the locked joint at q[locked]; False when there is none."""
    n = q0.shape[0]
    k = locked if locked >= 0 else int(g[8 * n + 16])
    if k < 0 or k >= n or g[k] < 0.0:
        return False
    v = q[k]
    geometry = work[0:SPHERICAL_SIZE]
    q6 = view2d(work, SPHERICAL_SIZE, CLOSED_FORM_MAX_ANSWERS, 6)
    o = SPHERICAL_SIZE + 6 * CLOSED_FORM_MAX_ANSWERS
    exact6 = work[o:o + CLOSED_FORM_MAX_ANSWERS]
    count, _ = _solve_locked(g, n, k, v, target, geometry, work[SPHERICAL_SIZE:o], q6, exact6)
    best, best_d, best_exact = -1, math.inf, False
    for a in range(count):
        exact = exact6[a] > 0.0
        if best_exact and not exact:
            continue
        d = 0.0
        inside = True
        j = 0
        for i in range(n):
            if i == k:
                continue
            t = q6[a, j]
            j += 1
            if g[n + i] > 0.0:
                inside = inside and (continuous[i] or lower[i] <= t <= upper[i])
                e = t - q0[i]
            else:
                t = nearest_turn(t, q0[i], lower[i], upper[i], continuous[i])
                inside = inside and not math.isnan(t)
                e = t - q0[i]
                if continuous[i]:
                    e = e - 2.0 * math.pi * math.floor(e / (2.0 * math.pi) + 0.5)
            d += e * e
        if inside and (d < best_d or (exact and not best_exact)):
            best, best_d, best_exact = a, d, exact
    if best < 0:
        return False
    j = 0
    for i in range(n):
        if i == k:
            q[i] = v
            continue
        t = q6[best, j]
        j += 1
        q[i] = t if g[n + i] > 0.0 else nearest_turn(t, q0[i], lower[i], upper[i], continuous[i])
    return True


@numba.njit(cache=True)
def free_all(g, target, raw_q, raw_exact):
    """ik_all's raw answers of the locked chain (module docstring): v at column k; the count."""
    fg, buf = g
    n = raw_q.shape[1] // 3  # the angles, then the cosines, then the sines
    k = int(buf[0])
    v = buf[1]
    geometry = buf[8:8 + SPHERICAL_SIZE]
    o = 8 + SPHERICAL_SIZE
    q6 = view2d(buf, o, CLOSED_FORM_MAX_ANSWERS, 18)  # angles, cosines, sines (closed_form_pick.store_angles)
    exact6 = buf[o + 18 * CLOSED_FORM_MAX_ANSWERS:o + 19 * CLOSED_FORM_MAX_ANSWERS]
    count, holds = _solve_locked(fg, n, k, v, target, geometry, buf[o:o + 18 * CLOSED_FORM_MAX_ANSWERS], q6, exact6)
    buf[2] = 1.0 if holds else 0.0
    count = min(count, raw_q.shape[0])
    cv, sv = math.cos(v), math.sin(v)
    for a in range(count):
        j = 0
        for i in range(n):
            if i == k:
                raw_q[a, i], raw_q[a, n + i], raw_q[a, 2 * n + i] = v, cv, sv
            else:
                raw_q[a, i], raw_q[a, n + i], raw_q[a, 2 * n + i] = q6[a, j], q6[a, 6 + j], q6[a, 12 + j]
                j += 1
        raw_exact[a] = exact6[a]
    return count
