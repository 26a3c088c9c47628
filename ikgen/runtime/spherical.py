"""Closed-form IK of 6-joint arms with a spherical wrist (axes 4, 5, 6 meet at a point c: the
Puma 560, KUKA / ABB / Fanuc industrial arms, the Stanford arm), and, mirrored, of arms with a
spherical joint at the base (axes 1-3 meet).

Product-of-exponentials form as in ``closed_form``: T(q) = e1(q1) ... e6(q6) M. Joints 4-6 leave c
in place, so the wrist point w = p - R (p_M - c) (R = R_target R_M^T) is where joints 1-3 must carry
c: e1 e2 e3 (c) = w. Its answers by the first three axes:

    spherical_two_parallel    axes 2, 3 parallel (h): h . x is kept by joints 2, 3, so
                              h . rot(h1, -q1) (w - o1) = h . (c - o1) gives q1 (sp4), the distance
                              |e3(c) - o2| = |e1^-1(w) - o2| gives q3 (sp3), then q2 (sp1): 2 x 2
    spherical_two_intersecting  axes 1, 2 meet at p12: |e3(c) - p12| = |w - p12| gives q3 (sp3),
                              then rot(h1, q1) rot(h2, q2) (e3(c) - p12) = w - p12 gives q1, q2 (sp2)
    spherical_two_intersecting_prismatic  the same with joint 3 prismatic (the Stanford arm):
                              |c + q3 h3 - p12| = |w - p12| is a quadratic in q3
    spherical                 general axes 1-3: rot(h1, -q1) (w - o1) + o1 - o2 =
                              rot(h2, q2) (o3 - o2 + rot(h3, q3) (c - o3)) is sp5 (up to 4)

then the wrist, R4 R5 R6 = Rw = (R1 R2 R3)^T R: h4 . rot(h5, q5) h6 = h4 . Rw h6 gives q5
(sp4_towards: accurate where the two wrist answers merge), h4 = R6^T R5^T ... gives q6 (sp1 on
Rw^T h4), and q4 comes from the turn of x4 normal to h4 (sp1), which keeps R4 R5 R6 = Rw to
rounding even where q4 and q6 alone are ill-determined (axes 4 and 6 lined up). Up to 8 answers.

The geometry ``g`` (float64[layout.SPHERICAL_SIZE], family_geometry.pack_geometry):
    h1, ..., h6 (18), o1, o2, o3 (9), c (3), u = p_M - c (3), R_M (row-major, 9), x4 (a unit
    vector normal to h4), p12 (where axes 1 and 2 meet; zeros when they do not).
"""
from __future__ import annotations

import math

import numba
import numpy as np

from ikgen.runtime.closed_form_pick import (
    atan2_unit,
    inverse_pose_columns,
    pick_nearest,
    pose_columns,
    reverse_angles,
    reverse_rows,
    store_angles,
    store_rows,
)
from ikgen.runtime.subproblems import add, dot, mat, mat_t, neg, rot, scale, sp1, sp2, sp3, sp4, sp4_towards, sub, vec
from ikgen.runtime.subproblems5 import sp5

TWO_PARALLEL, TWO_INTERSECTING, TWO_INTERSECTING_PRISMATIC, GENERAL = 0, 1, 2, 3
_PRISMATIC3 = 1 << 2  # joint 3 prismatic (closed_form_pick's bit mask)


@numba.njit(inline="always")
def _wrist(g, r0, r1, r2, c1, s1, c2, s2, c3, s3, prismatic3, position, store, out, count, angles):
    """The wrist answers for one answer (q1, q2, q3) of the position, stored from index count;
    returns the new count. position: the flag of (q1, q2, q3) (closed_form_pick): 1.0 exact, 0.0
    approximate, -1.0 least squares (the wrist centre is out of this branch's reach whatever the
    wrist does: no polish makes it an answer). angles: store takes the angles too (store_angles);
    q1-q3's are computed once for the wrist's answers."""
    h1, h2, h3, h4, h5, h6 = vec(g, 0), vec(g, 3), vec(g, 6), vec(g, 9), vec(g, 12), vec(g, 15)
    x4 = vec(g, 42)
    # Rw y = R3^T R2^T R1^T R y and Rw^T y = R^T R1 R2 R3 y
    Rh6 = mat(r0, r1, r2, h6)
    v = rot(h1, c1, -s1, Rh6)
    v = rot(h2, c2, -s2, v)
    if not prismatic3:
        v = rot(h3, c3, -s3, v)
    y = h4 if prismatic3 else rot(h3, c3, s3, h4)
    y = rot(h1, c1, s1, rot(h2, c2, s2, y))
    Rwt_h4 = mat_t(r0, r1, r2, y)
    a1, a2 = (atan2_unit(s1, c1), atan2_unit(s2, c2)) if angles else (0.0, 0.0)
    a3 = c3 if prismatic3 else (atan2_unit(s3, c3) if angles else 0.0)
    ca, sa, cb, sb, count5, exact5 = sp4_towards(h4, h5, h6, v)
    for i5 in range(count5):
        c5, s5 = (ca, sa) if i5 == 0 else (cb, sb)
        c6, s6 = sp1(h6, Rwt_h4, rot(h5, c5, -s5, h4))
        z = rot(h5, c5, -s5, x4)
        z = mat(r0, r1, r2, rot(h6, c6, -s6, z))
        z = rot(h1, c1, -s1, z)
        z = rot(h2, c2, -s2, z)
        if not prismatic3:
            z = rot(h3, c3, -s3, z)
        c4, s4 = sp1(h4, x4, z)
        wrist = (atan2_unit(s4, c4), atan2_unit(s5, c5), atan2_unit(s6, c6)) if angles else (0.0, 0.0, 0.0)
        store(out, count, min(position, 1.0 if exact5 else 0.0), (c1, c2, c3, c4, c5, c6), (s1, s2, s3, s4, s5, s6),
              _PRISMATIC3 if prismatic3 else 0, (a1, a2, a3) + wrist)
        count += 1
    return count


@numba.njit(inline="always")
def _spherical(g, variant, t0, t1, t2, p, store, out, angles):
    """Every answer of the spherical-wrist family ``variant`` for the pose (rotation columns t0,
    t1, t2, position p), each passed to store; returns their count. angles: as for _wrist."""
    h1, h2, h3 = vec(g, 0), vec(g, 3), vec(g, 6)
    o1, o2, o3, c, u = vec(g, 18), vec(g, 21), vec(g, 24), vec(g, 27), vec(g, 30)
    p12 = vec(g, 45)
    r0 = mat(t0, t1, t2, vec(g, 33))  # R = R_target R_M^T by columns
    r1 = mat(t0, t1, t2, vec(g, 36))
    r2 = mat(t0, t1, t2, vec(g, 39))
    w = sub(p, mat(r0, r1, r2, u))
    count = 0
    if variant == TWO_PARALLEL:
        w_o1 = sub(w, o1)
        ca, sa, cb, sb, count1, exact1 = sp4(h2, neg(h1), w_o1, dot(h2, sub(c, o1)))
        for i1 in range(count1):
            c1, s1 = (ca, sa) if i1 == 0 else (cb, sb)
            w1 = sub(add(o1, rot(h1, c1, -s1, w_o1)), o2)  # e1^-1(w) - o2
            cc, sc, cd, sd, count3, exact3 = sp3(h3, sub(c, o3), sub(o2, o3), math.sqrt(dot(w1, w1)))
            for i3 in range(count3):
                c3, s3 = (cc, sc) if i3 == 0 else (cd, sd)
                c2, s2 = sp1(h2, add(sub(o3, o2), rot(h3, c3, s3, sub(c, o3))), w1)
                position = 1.0 if exact1 and exact3 else -1.0
                count = _wrist(g, r0, r1, r2, c1, s1, c2, s2, c3, s3, False, position, store, out, count, angles)
    elif variant == TWO_INTERSECTING or variant == TWO_INTERSECTING_PRISMATIC:
        wp = sub(w, p12)
        r = math.sqrt(dot(wp, wp))
        prismatic3 = variant == TWO_INTERSECTING_PRISMATIC
        cc, sc, cd, sd, d_a, d_b = 1.0, 0.0, 1.0, 0.0, 0.0, 0.0
        if prismatic3:
            cp = sub(c, p12)  # |cp + d h3|^2 = r^2: d^2 + 2 b d + (|cp|^2 - r^2) = 0
            b = dot(h3, cp)
            disc = b * b - (dot(cp, cp) - r * r)
            exact3 = disc >= -1e-9 * (1.0 + r * r)
            root = math.sqrt(max(disc, 0.0))
            d_a, d_b = -b + root, -b - root
            count3 = 2 if root > 0.0 else 1
        else:
            cc, sc, cd, sd, count3, exact3 = sp3(h3, sub(c, o3), sub(p12, o3), r)
        for i3 in range(count3):
            if prismatic3:
                c3, s3 = (d_a, 0.0) if i3 == 0 else (d_b, 0.0)
                v = add(sub(c, p12), scale(c3, h3))
            else:
                c3, s3 = (cc, sc) if i3 == 0 else (cd, sd)
                v = add(sub(o3, p12), rot(h3, c3, s3, sub(c, o3)))
            c1a, s1a, c2a, s2a, c1b, s1b, c2b, s2b, count12, exact12 = sp2(neg(h1), wp, h2, v)
            for i12 in range(count12):
                c1, s1, c2, s2 = (c1a, s1a, c2a, s2a) if i12 == 0 else (c1b, s1b, c2b, s2b)
                position = 1.0 if exact3 and exact12 else -1.0
                count = _wrist(g, r0, r1, r2, c1, s1, c2, s2, c3, s3, prismatic3, position, store, out, count, angles)
    else:
        sols, n5, exact5 = sp5(sub(o1, o2), neg(h1), sub(w, o1), h2, sub(o3, o2), h3, sub(c, o3))
        for i in range(n5):
            o = 6 * i
            count = _wrist(g, r0, r1, r2, sols[o], sols[o + 1], sols[o + 2], sols[o + 3], sols[o + 4], sols[o + 5],
                           False, 1.0 if exact5 else 0.0, store, out, count, angles)  # sp5's roots: polished
    return count


# the entry points (runtime/family_solvers.py): one pair per variant, and their mirrored forms
# (a spherical joint at the base: the family on the chain read from the tool, joints 6..1). They
# pass the variant and the mirrored flag as run-time values (int64, bool): as literals numba would
# compile _seed and _all once per family (~30 s each) instead of once.
@numba.njit(cache=True)
def _seed(g, variant, mirrored, target, q0, lower, upper, continuous, q, work):
    t0, t1, t2, p = inverse_pose_columns(target) if mirrored else pose_columns(target)
    count = _spherical(g, variant, t0, t1, t2, p, store_rows, (work,), False)
    prismatic = _PRISMATIC3 if variant == TWO_INTERSECTING_PRISMATIC else 0
    if mirrored:
        reverse_rows(work, count)
        prismatic = (1 << 3) if prismatic else 0
    return pick_nearest(work, count, q0, lower, upper, continuous, prismatic, q)


@numba.njit(cache=True)
def _all(g, variant, mirrored, target, q_out, exact_out):
    t0, t1, t2, p = inverse_pose_columns(target) if mirrored else pose_columns(target)
    count = _spherical(g, variant, t0, t1, t2, p, store_angles, (q_out, exact_out), True)
    if mirrored:
        reverse_angles(q_out, count)
    return count


@numba.njit(cache=True)
def spherical_two_parallel_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """The answer nearest q0 within the limits into q (runtime/family_solvers.py's contract)."""
    return _seed(g, numba.int64(TWO_PARALLEL), np.bool_(False), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_parallel_all(g, target, q_out, exact_out):
    """Every raw answer (runtime/family_solvers.py's contract); up to 8."""
    return _all(g, numba.int64(TWO_PARALLEL), np.bool_(False), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_two_intersecting_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(TWO_INTERSECTING), np.bool_(False), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_intersecting_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(TWO_INTERSECTING), np.bool_(False), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_two_intersecting_prismatic_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(TWO_INTERSECTING_PRISMATIC), np.bool_(False), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_intersecting_prismatic_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(TWO_INTERSECTING_PRISMATIC), np.bool_(False), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(GENERAL), np.bool_(False), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(GENERAL), np.bool_(False), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_two_parallel_mirrored_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(TWO_PARALLEL), np.bool_(True), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_parallel_mirrored_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(TWO_PARALLEL), np.bool_(True), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_two_intersecting_mirrored_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(TWO_INTERSECTING), np.bool_(True), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_intersecting_mirrored_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(TWO_INTERSECTING), np.bool_(True), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_two_intersecting_prismatic_mirrored_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(TWO_INTERSECTING_PRISMATIC), np.bool_(True), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_two_intersecting_prismatic_mirrored_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(TWO_INTERSECTING_PRISMATIC), np.bool_(True), target, q_out, exact_out)


@numba.njit(cache=True)
def spherical_mirrored_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    return _seed(g, numba.int64(GENERAL), np.bool_(True), target, q0, lower, upper, continuous, q, work)


@numba.njit(cache=True)
def spherical_mirrored_all(g, target, q_out, exact_out):
    return _all(g, numba.int64(GENERAL), np.bool_(True), target, q_out, exact_out)
