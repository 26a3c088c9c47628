"""Closed-form IK of the "three parallel, two intersecting" family (the UR arms), and the start of
arms without a closed form.

Kinematics in product-of-exponentials form, all vectors in the base frame at q = 0: joint i
turns about the line through o_i along h_i, and T(q) = e1(q1) ... e6(q6) T(0), where e_i is
the rotation about that line (subproblems in ``subproblems``; the families' common storing and
picking in ``closed_form_pick``).

Axes 2, 3, 4 parallel (h) and axes 5, 6 meeting at a point c: up to 8 exact answers. The wrist
point w = p - R (p_M - c) is where c must go; axes 2-4 keep h . x fixed, which gives q1 (sp4);
the orientation's h component gives q5 (sp4_towards) and q6 (sp1); q2 + q3 + q4 is what remains of the
rotation (sp1); the planar 3-link position gives q3 (sp3) and q2 (sp1).

The geometry ``g`` (float64[layout.THREE_PARALLEL_SIZE], family_geometry.pack_geometry):
    h1, h, h5, h6, x (a unit vector normal to h), o1, o2, c, u = p_M - c, R_M (row-major, 9),
    a = o3 - o2, b = o4 - o3, c4 = c - o4, d1 = h . (c - o1), signs s2, s3, s4 of h2, h3, h4 along h.
"""
from __future__ import annotations

import math

import numba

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
from ikgen.runtime.joint_space import wrap_angle
from ikgen.runtime.subproblems import add, dot, mat, mat_t, neg, rot, sp1, sp3, sp4, sp4_towards, sub, vec

# |h . R5 h6|^2 above this: the wrist is near its singularity (axis 6 along axes 2-4) and
# q2 + q3 + q4 comes from the turn of x normal to h instead of from R5 h6
_WRIST_ALIGNED = 0.999
# 1 - |h . R5 h6|^2 (sin^2 q5) below this: a least-squares elbow (sp3) may still be reached along
# the wrist's continuum of q4, q6 splits, which moves where joints 2-3 must carry the wrist; so
# ik_all polishes such a root. Of 3000 UR5 targets (a third within 1e-2 of q5 = 0 or pi), the 87
# answers only that polish found all had |sin q5| < 1e-8; the 1306 polishes that failed (each
# ~60 iterations) came from roots farther from alignment. Above it the branch is out of reach.
_POLISH_ALIGNED = 1e-6


@numba.njit(inline="always")
def no_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """For arms without a closed form: never a start."""
    return False


@numba.njit(inline="always")
def no_all(g, target, q_out, exact_out):
    """For arms without a closed form: no answers."""
    return 0


@numba.njit(inline="always")
def _three_parallel(g, t0, t1, t2, p, store, out, angles):
    """Every answer of the family for the target pose (columns t0, t1, t2 of its rotation, its
    position p), each passed to store (closed_form_pick); returns their count. angles: store takes
    the answers' angles too (store_angles), each computed once where answers share it (q1 by four,
    q5, q6 by two; q4 = theta - q2 - q3 with no atan2 of its own): 30 atan2 for 8 answers, not 48."""
    h1, h, h5, h6, x = vec(g, 0), vec(g, 3), vec(g, 6), vec(g, 9), vec(g, 12)
    o1, o2, u = vec(g, 15), vec(g, 18), vec(g, 24)  # c itself (g[21:24]) enters through u and c4
    a, b, c4 = vec(g, 36), vec(g, 39), vec(g, 42)
    d1, sg2, sg3, sg4 = g[45], g[46], g[47], g[48]
    # R = R_target R_M^T by columns: column j is R_target times row j of R_M
    r0 = mat(t0, t1, t2, vec(g, 27))
    r1 = mat(t0, t1, t2, vec(g, 30))
    r2 = mat(t0, t1, t2, vec(g, 33))
    w = sub(p, mat(r0, r1, r2, u))
    w_o1 = sub(w, o1)
    Rh6 = mat(r0, r1, r2, h6)
    count = 0
    ca, sa, cb, sb, count1, exact1 = sp4(h, neg(h1), w_o1, d1)
    for i1 in range(count1):
        c1, s1 = (ca, sa) if i1 == 0 else (cb, sb)
        a1 = atan2_unit(s1, c1) if angles else 0.0
        R1h = rot(h1, c1, s1, h)
        R1tRh6 = rot(h1, c1, -s1, Rh6)
        # h . rot(h5, q5) h6 = h . R1^T R h6, in the form that stays exact as q5 -> 0 (axis 6 along h)
        cc, sc, cd, sd, count5, exact5 = sp4_towards(h, h5, h6, R1tRh6)
        w1 = add(o1, rot(h1, c1, -s1, w_o1))  # e1^-1(w): where axes 2-4 must carry c
        p6 = mat_t(r0, r1, r2, R1h)
        for i5 in range(count5):
            c5, s5 = (cc, sc) if i5 == 0 else (cd, sd)
            c6, s6 = sp1(h6, p6, rot(h5, c5, -s5, h))
            # rot(h, q2 + q3 + q4) R5 R6 = R1^T R, so rot(h, q2 + q3 + q4) (R5 h6) = R1^T R h6; near
            # the wrist singularity (R5 h6 along h) its angle comes from the turn of x normal to h:
            # rot(h, q2 + q3 + q4) = R1^T R R6^T R5^T
            v5 = rot(h5, c5, s5, h6)
            along = dot(h, v5)
            if along * along < _WRIST_ALIGNED:
                ct, st = sp1(h, v5, R1tRh6)
            else:
                ct, st = sp1(h, x, rot(h1, c1, -s1, mat(r0, r1, r2, rot(h6, c6, -s6, rot(h5, c5, -s5, x)))))
            a5, a6, theta = (atan2_unit(s5, c5), atan2_unit(s6, c6), atan2_unit(st, ct)) if angles else (0.0, 0.0, 0.0)
            dvec = sub(sub(w1, o2), rot(h, ct, st, c4))
            ce, se, cf, sf, count3, exact3 = sp3(h, b, neg(a), math.sqrt(dot(dvec, dvec)))
            flag = 1.0 if exact1 and exact5 and exact3 else (
                0.0 if exact1 and 1.0 - along * along < _POLISH_ALIGNED else -1.0)
            for i3 in range(count3):
                c3, s3 = (ce, se) if i3 == 0 else (cf, sf)
                c2, s2 = sp1(h, add(a, rot(h, c3, s3, b)), dvec)
                # joint 4 turns by theta - phi2 - phi3; joints 2-4 turn by s_i times their angle
                c23, s23 = c2 * c3 - s2 * s3, s2 * c3 + c2 * s3
                c4_, s4_ = ct * c23 + st * s23, st * c23 - ct * s23
                a2, a3 = (atan2_unit(s2, c2), atan2_unit(s3, c3)) if angles else (0.0, 0.0)
                store(out, count, flag, (c1, c2, c3, c4_, c5, c6), (s1, sg2 * s2, sg3 * s3, sg4 * s4_, s5, s6), 0,
                      (a1, sg2 * a2, sg3 * a3, sg4 * wrap_angle(theta - a2 - a3), a5, a6))
                count += 1
    return count


# not inlined into the caller at numba's level: numba's parallel array analysis (ik_batch's prange)
# trips over the tuple unpacking here ("Dimension mismatch"); LLVM still inlines the call
@numba.njit(cache=True)
def three_parallel_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """Write into q the closed-form answer nearest q0 within the limits, exact answers first;
    False when none lies within the limits (q is then scratch). target: (4, 4) T_base_tool;
    q0, q: (6,); work: float64[layout.CLOSED_FORM_WORK] scratch."""
    t0, t1, t2, p = pose_columns(target)
    count = _three_parallel(g, t0, t1, t2, p, store_rows, (work,), False)
    return pick_nearest(work, count, q0, lower, upper, continuous, 0, q)


@numba.njit(cache=True)
def three_parallel_all(g, target, q_out, exact_out):
    """Every closed-form answer for target (4, 4) T_base_tool: q_out[k] (angles in [-pi, pi],
    limits not applied), exact_out[k] 1.0 exact or 0.0 least squares (the target out of reach);
    q_out: float64[layout.CLOSED_FORM_MAX_ANSWERS, 6], exact_out: float64[MAX]. Returns the count
    (up to 8)."""
    t0, t1, t2, p = pose_columns(target)
    return _three_parallel(g, t0, t1, t2, p, store_angles, (q_out, exact_out), True)


@numba.njit(cache=True)
def three_parallel_mirrored_seed(g, target, q0, locked, lower, upper, continuous, q, work):
    """three_parallel_seed for a chain of the family read from the tool to the base (g packed
    for ``three_parallel_mirrored``: axes 5-3 parallel, axes 2 and 1 meeting)."""
    t0, t1, t2, p = inverse_pose_columns(target)
    count = _three_parallel(g, t0, t1, t2, p, store_rows, (work,), False)
    reverse_rows(work, count)
    return pick_nearest(work, count, q0, lower, upper, continuous, 0, q)


@numba.njit(cache=True)
def three_parallel_mirrored_all(g, target, q_out, exact_out):
    """three_parallel_all for the mirrored chain (see three_parallel_mirrored_seed)."""
    t0, t1, t2, p = inverse_pose_columns(target)
    count = _three_parallel(g, t0, t1, t2, p, store_angles, (q_out, exact_out), True)
    reverse_angles(q_out, count)
    return count
