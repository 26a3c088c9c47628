"""Closed-form starts: the exact IK of arms whose geometry allows one, as the first DLS start.

A numeric loop from a table row needs several iterations and restarts when it lands in a local
minimum; the closed form lands on an answer directly, and the loop only confirms it
(its FK, residual and limits decide success, as for any start). Which arms qualify and their
geometry are found at build time (``ikgen.analysis.closed_form``); this module is the jitted part.

Kinematics in product-of-exponentials form, all vectors in the base frame at q = 0: joint i
turns about the line through o_i along h_i, and T(q) = e1(q1) ... e6(q6) T(0), where e_i is
the rotation about that line. The subproblems are those of Paden-Kahan (IK-Geo's numbering):

    sp1: the angle t with rot(k, t) p = q                       (least squares when |p'| != |q'|)
    sp4: the angles t with h . rot(k, t) p = d                  (0, 1 or 2; least squares if none)
    sp3: the angles t with |rot(k, t) p1 - p2| = d              (reduced to sp4)

``three_parallel_seed``: 6 revolute joints, axes 2, 3, 4 parallel (h) and axes 5, 6 meeting at
a point c (the UR family, IK-Geo's "three parallel, two intersecting"): up to 8 exact answers.
The wrist point w = p - R (p_M - c) is where c must go; axes 2-4 keep h . x fixed, which gives
q1 (sp4); the orientation's h component gives q5 (sp4) and q6 (sp1); q2 + q3 + q4 is what
remains of the rotation (sp1); the planar 3-link position gives q3 (sp3) and q2 (sp1).

The geometry ``g`` (float64[layout.THREE_PARALLEL_SIZE], written by the code generator):
    h1, h, h5, h6, x (a unit vector normal to h), o1, o2, c, u = p_M - c, R_M (row-major, 9),
    a = o3 - o2, b = o4 - o3, c4 = c - o4, d1 = h . (c - o1), signs s2, s3, s4 of h2, h3, h4 along h.
"""
from __future__ import annotations

import math

import numba

from ikgen.runtime.angles import TWO_PI
from ikgen.runtime.joint_space import wrap_angle
from ikgen.runtime.layout import THREE_PARALLEL_SIZE  # noqa: F401  (the layout below)

_PER_TURN = 1.0 / TWO_PI
_PER_QUARTER = 2.0 / math.pi
_QUARTER_HI = 1.5707963267341256  # pi/2 in two parts (Cody-Waite): r exact to ~1e-16
_QUARTER_LO = 6.07710050650619224932e-11
_DEGENERATE = 1e-12  # |A| + |B| below this: the angle does not change the sp4 value (any angle)


@numba.njit(inline="always")
def _v(g, i):
    return g[i], g[i + 1], g[i + 2]


@numba.njit(inline="always")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@numba.njit(inline="always")
def _cross(a, b):
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


@numba.njit(inline="always")
def _add(a, b):
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@numba.njit(inline="always")
def _sub(a, b):
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@numba.njit(inline="always")
def _rot(k, c, s, p):
    """rot(k, t) p for unit k, with c = cos t and s = sin t (Rodrigues)."""
    kp = (1.0 - c) * _dot(k, p)
    x = _cross(k, p)
    return (c * p[0] + s * x[0] + kp * k[0], c * p[1] + s * x[1] + kp * k[1], c * p[2] + s * x[2] + kp * k[2])


@numba.njit(inline="always")
def _mat(c0, c1, c2, v):
    """The 3x3 matrix of columns c0, c1, c2 times v."""
    return (c0[0] * v[0] + c1[0] * v[1] + c2[0] * v[2], c0[1] * v[0] + c1[1] * v[1] + c2[1] * v[2],
            c0[2] * v[0] + c1[2] * v[1] + c2[2] * v[2])


@numba.njit(inline="always")
def _mat_t(c0, c1, c2, v):
    """The transpose of the matrix of columns c0, c1, c2 times v."""
    return _dot(c0, v), _dot(c1, v), _dot(c2, v)


@numba.njit(inline="always")
def _unit(x, y):
    """(x, y) / |(x, y)|: the cosine and sine of atan2(y, x) without the atan2 ((1, 0) at 0)."""
    r = math.sqrt(x * x + y * y)
    if r < 1e-300:
        return 1.0, 0.0
    inv = 1.0 / r
    return x * inv, y * inv


@numba.njit(inline="always")
def sp1(k, p, q):
    """(cos t, sin t) of the angle t that best turns p onto q about the unit axis k."""
    return _unit(_dot(p, q) - _dot(k, p) * _dot(k, q), _dot(k, _cross(p, q)))


@numba.njit(inline="always")
def sp4(h, k, p, d):
    """(cos t1, sin t1, cos t2, sin t2, count, exact) for the angles t with h . rot(k, t) p = d:
    count 2 (two answers) or 1 (a double root, a degenerate case, or least squares: the t nearest
    to d, exact False). Angles as (cos, sin) pairs: the caller needs those, and atan2 / acos
    would dominate the closed form's cost."""
    hk = _dot(h, k)
    kp = _dot(k, p)
    A = _dot(h, p) - kp * hk  # h . rot(k, t) p = kp hk + A cos t + B sin t
    B = _dot(h, _cross(k, p))
    C = d - kp * hk
    R = math.sqrt(A * A + B * B)
    if R < _DEGENERATE:
        return 1.0, 0.0, 1.0, 0.0, 1, abs(C) < 1e-9
    inv = 1.0 / R
    cp, sp = A * inv, B * inv  # t = phi +- acos(C / R), phi = atan2(B, A)
    ratio = C * inv
    if ratio >= 1.0:
        return cp, sp, cp, sp, 1, ratio <= 1.0 + 1e-9
    if ratio <= -1.0:
        return -cp, -sp, -cp, -sp, 1, ratio >= -1.0 - 1e-9
    cd = ratio
    sd = math.sqrt(1.0 - ratio * ratio)
    return cp * cd - sp * sd, sp * cd + cp * sd, cp * cd + sp * sd, sp * cd - cp * sd, 2, True


@numba.njit(inline="always")
def sp3(k, p1, p2, d):
    """The angles t with |rot(k, t) p1 - p2| = d, as sp4 returns them."""
    k1 = _dot(k, p1)
    k2 = _dot(k, p2)
    a = (p1[0] - k1 * k[0], p1[1] - k1 * k[1], p1[2] - k1 * k[2])  # the parts normal to k
    b = (p2[0] - k2 * k[0], p2[1] - k2 * k[1], p2[2] - k2 * k[2])
    delta = k1 - k2
    # |rot a - b|^2 + delta^2 = d^2  <=>  b . rot(k, t) a = (|a|^2 + |b|^2 + delta^2 - d^2) / 2
    return sp4(b, k, a, 0.5 * (_dot(a, a) + _dot(b, b) + delta * delta - d * d))


@numba.njit(inline="always")
def _nearest_turn(t, q0, lower, upper, continuous):
    """The value t + 2 pi j nearest q0 within [lower, upper] (into [-pi, pi) for a continuous
    joint); NaN when no turn of t lies within the limits."""
    if continuous:
        return wrap_angle(t)  # as the loop keeps continuous joints
    t = t + TWO_PI * math.floor((q0 - t) * _PER_TURN + 0.5)
    if t > upper:
        t -= TWO_PI
    elif t < lower:
        t += TWO_PI
    if t < lower or t > upper:
        return math.nan
    return t


@numba.njit(inline="always")
def _cos_sin(x):
    """(cos x, sin x) to ~2e-9, for ranking the answers by their distance to q0 only: a quadrant
    and polynomials without branches, cheaper than libm's sin and cos. x within +-1e6 rad."""
    j = math.floor(x * _PER_QUARTER + 0.5)
    r = (x - j * _QUARTER_HI) - j * _QUARTER_LO  # in [-pi/4, pi/4]
    r2 = r * r
    s = r * (1.0 + r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0 + r2 * (1.0 / 362880.0)))))
    c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40320.0 + r2 * (-1.0 / 3628800.0)))))
    k = int(j) & 3  # cos: c, -s, -c, s and sin: s, c, -s, -c for quadrants 0..3
    odd = (k & 1) == 1
    cos_sign = 1.0 - 2.0 * (((k + 1) >> 1) & 1)
    sin_sign = 1.0 - 2.0 * ((k >> 1) & 1)
    return (s if odd else c) * cos_sign, (c if odd else s) * sin_sign


@numba.njit(inline="always")
def no_seed(g, target, q0, n, lower, upper, continuous, q, work):
    """For arms without a closed form: never a start."""
    return False


@numba.njit(inline="always")
def _store(work, k, exact, cos_q0, sin_q0, c1, s1, c2, s2, c3, s3, c4, s4, c5, s5, c6, s6):
    """Answer k: its joints' cosines and sines, exact flag and distance to q0, sum of 1 - cos(q - q0)
    (monotone in each joint's distance modulo a turn: every turn of an answer is the same pose)."""
    o = 14 * k
    cs = (c1, c2, c3, c4, c5, c6)
    ss = (s1, s2, s3, s4, s5, s6)
    dist = 0.0
    for i in range(6):
        work[o + i] = cs[i]
        work[o + 6 + i] = ss[i]
        dist += 1.0 - (cs[i] * cos_q0[i] + ss[i] * sin_q0[i])
    work[o + 12] = 1.0 if exact else 0.0
    work[o + 13] = dist


# not inlined into the caller at numba's level: numba's parallel array analysis (ik_batch's prange)
# trips over the tuple unpacking here ("Dimension mismatch"); LLVM still inlines the call
@numba.njit
def three_parallel_seed(g, target, q0, n, lower, upper, continuous, q, work):
    """Write into q the closed-form answer (see the module docstring) nearest q0 within the
    limits, exact answers first; False when none lies within the limits (q is then scratch). target: (4, 4)
    T_base_tool; q0, q: (6,); work: float64[layout.CLOSED_FORM_WORK] scratch.

    Angles stay (cos, sin) pairs until one answer is chosen, and the distance to q0 is
    1 - cos(q - q0) per joint: 6 polynomial sine/cosine pairs of q0 and 6 atan2 for the chosen
    answer instead of ~30 atan2 and acos for all 8; q2 + q3 + q4 comes from R5 h6 (one rotation
    instead of four)."""
    h1, h, h5, h6, x = _v(g, 0), _v(g, 3), _v(g, 6), _v(g, 9), _v(g, 12)
    o1, o2, u = _v(g, 15), _v(g, 18), _v(g, 24)  # c itself (g[21:24]) enters through u and c4
    a, b, c4 = _v(g, 36), _v(g, 39), _v(g, 42)
    d1, sg2, sg3, sg4 = g[45], g[46], g[47], g[48]
    c0, s0 = _cos_sin(q0[0])
    c1_, s1_ = _cos_sin(q0[1])
    c2_, s2_ = _cos_sin(q0[2])
    c3_, s3_ = _cos_sin(q0[3])
    c4_, s4_ = _cos_sin(q0[4])
    c5_, s5_ = _cos_sin(q0[5])
    cos_q0 = (c0, c1_, c2_, c3_, c4_, c5_)
    sin_q0 = (s0, s1_, s2_, s3_, s4_, s5_)
    # R = R_target R_M^T by columns: column j is R_target times row j of R_M
    t0 = (target[0, 0], target[1, 0], target[2, 0])
    t1 = (target[0, 1], target[1, 1], target[2, 1])
    t2 = (target[0, 2], target[1, 2], target[2, 2])
    r0 = _mat(t0, t1, t2, _v(g, 27))
    r1 = _mat(t0, t1, t2, _v(g, 30))
    r2 = _mat(t0, t1, t2, _v(g, 33))
    w = _sub((target[0, 3], target[1, 3], target[2, 3]), _mat(r0, r1, r2, u))
    w_o1 = _sub(w, o1)
    Rh6 = _mat(r0, r1, r2, h6)
    count = 0
    ca, sa, cb, sb, count1, exact1 = sp4(h, (-h1[0], -h1[1], -h1[2]), w_o1, d1)
    for i1 in range(count1):
        c1, s1 = (ca, sa) if i1 == 0 else (cb, sb)
        R1h = _rot(h1, c1, s1, h)
        cc, sc, cd, sd, count5, exact5 = sp4(h, h5, h6, _dot(R1h, Rh6))
        w1 = _add(o1, _rot(h1, c1, -s1, w_o1))  # e1^-1(w): where axes 2-4 must carry c
        p6 = _mat_t(r0, r1, r2, R1h)
        R1tRh6 = _rot(h1, c1, -s1, Rh6)
        for i5 in range(count5):
            c5, s5 = (cc, sc) if i5 == 0 else (cd, sd)
            c6, s6 = sp1(h6, p6, _rot(h5, c5, -s5, h))
            # rot(h, q2 + q3 + q4) R5 R6 = R1^T R, so rot(h, q2 + q3 + q4) (R5 h6) = R1^T R h6; near
            # the wrist singularity (R5 h6 along h) its angle comes from the turn of x normal to h:
            # rot(h, q2 + q3 + q4) = R1^T R R6^T R5^T
            v5 = _rot(h5, c5, s5, h6)
            along = _dot(h, v5)
            if along * along < 0.999:
                ct, st = sp1(h, v5, R1tRh6)
            else:
                ct, st = sp1(h, x, _rot(h1, c1, -s1, _mat(r0, r1, r2, _rot(h6, c6, -s6, _rot(h5, c5, -s5, x)))))
            dvec = _sub(_sub(w1, o2), _rot(h, ct, st, c4))
            ce, se, cf, sf, count3, exact3 = sp3(h, b, (-a[0], -a[1], -a[2]), math.sqrt(_dot(dvec, dvec)))
            for i3 in range(count3):
                c3, s3 = (ce, se) if i3 == 0 else (cf, sf)
                c2, s2 = sp1(h, _add(a, _rot(h, c3, s3, b)), dvec)
                # joint 4 turns by theta - phi2 - phi3; joints 2-4 turn by s_i times their angle
                c23, s23 = c2 * c3 - s2 * s3, s2 * c3 + c2 * s3
                c4_, s4_ = ct * c23 + st * s23, st * c23 - ct * s23
                _store(work, count, exact1 and exact5 and exact3, cos_q0, sin_q0, c1, s1, c2, sg2 * s2,
                       c3, sg3 * s3, c4_, sg4 * s4_, c5, s5, c6, s6)
                count += 1
    # nearest first (exact before least squares); the first whose joints all have a turn within
    # the limits is the start (every turn is within limits on the UR family: the first)
    for _ in range(count):
        pick = -1
        for k in range(count):
            if work[14 * k + 13] == work[14 * k + 13] and (
                    pick < 0 or work[14 * k + 12] > work[14 * pick + 12]
                    or (work[14 * k + 12] == work[14 * pick + 12] and work[14 * k + 13] < work[14 * pick + 13])):
                pick = k
        if pick < 0:
            return False
        o = 14 * pick
        inside = True
        for i in range(6):  # into q directly: no copy at the end
            q[i] = _nearest_turn(math.atan2(work[o + 6 + i], work[o + i]), q0[i], lower[i], upper[i], continuous[i])
            inside = inside and q[i] == q[i]
        if inside:
            return True
        work[o + 13] = math.nan  # tried: outside the limits
    return False
