"""What every closed-form family does with its answers: store them (as (cos, sin) rows for the
start, or as angles for the complete set), mirror them (a family solved on the reversed chain) and
pick the one nearest q0 within the limits.

A family's enumerator calls ``store(out, k, exact, cs, ss, prismatic, qs)`` once per answer k, with
``exact`` 1.0 (an exact answer), 0.0 (least squares, worth a polish: the loop may still reach
the target from it) or -1.0 (least squares of a branch out of reach: no polish makes it an
answer; for a start, the two kinds of least squares are alike; a bool is 1.0 or 0.0), cs, ss the 6 joints'
cosines and sines (a prismatic joint, bit i of ``prismatic``: its value in
cs[i], ss[i] unused), qs the joints' angles (prismatic: the value) when the enumerator was
asked for them (``store_angles`` reads those: an angle shared by several answers is computed once;
zeros otherwise). ``store_rows`` writes work rows for ``pick_nearest``: row k is
work[14 k : 14 k + 14] = cos (6), sin (6), exact flag, distance to q0 (filled by pick_nearest).
``store_angles`` writes the complete set's arrays: q_out[k] the angles in [-pi, pi] (prismatic
values as they are), exact_out[k] that flag. Answers past layout.CLOSED_FORM_MAX_ANSWERS are
dropped (no family has more).
"""
from __future__ import annotations

import math

import numba

from ikgen.runtime.angles import TWO_PI
from ikgen.runtime.joint_space import wrap_angle
from ikgen.runtime.layout import CLOSED_FORM_MAX_ANSWERS, CLOSED_FORM_ROW

_PER_TURN = 1.0 / TWO_PI
_PER_QUARTER = 2.0 / math.pi
_QUARTER_HI = 1.5707963267341256  # pi/2 in two parts (Cody-Waite): r exact to ~1e-16
_QUARTER_LO = 6.07710050650619224932e-11


@numba.njit(cache=True)
def pose_columns(target):
    """The columns of target's rotation and its position, as tuples (target: (4, 4))."""
    return ((target[0, 0], target[1, 0], target[2, 0]), (target[0, 1], target[1, 1], target[2, 1]),
            (target[0, 2], target[1, 2], target[2, 2]), (target[0, 3], target[1, 3], target[2, 3]))


@numba.njit(cache=True)
def inverse_pose_columns(target):
    """pose_columns of the inverse pose (R^T, -R^T p): what a mirrored chain must reach."""
    r0 = (target[0, 0], target[0, 1], target[0, 2])  # rows of R: the columns of R^T
    r1 = (target[1, 0], target[1, 1], target[1, 2])
    r2 = (target[2, 0], target[2, 1], target[2, 2])
    px, py, pz = target[0, 3], target[1, 3], target[2, 3]
    p = (-(target[0, 0] * px + target[1, 0] * py + target[2, 0] * pz),
         -(target[0, 1] * px + target[1, 1] * py + target[2, 1] * pz),
         -(target[0, 2] * px + target[1, 2] * py + target[2, 2] * pz))
    return r0, r1, r2, p


@numba.njit(cache=True)
def store_rows(out, k, exact, cs, ss, prismatic, qs):
    """Answer k as a (cos, sin) row of out[0] (the work buffer); see the module docstring."""
    if k >= CLOSED_FORM_MAX_ANSWERS:
        return
    work = out[0]
    o = CLOSED_FORM_ROW * k
    for i in range(6):
        work[o + i] = cs[i]
        work[o + 6 + i] = ss[i]
    work[o + 12] = 1.0 if exact > 0.0 else 0.0  # a start: exact or not (pick_nearest prefers exact)


# atan on [0, 1]: Cephes' rational form (atan.c, S. L. Moshier), relative error below 4e-16
_ATAN_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1, -7.500855792314704667340e1,
           -1.228866684490136173410e2, -6.485021904942025371773e1)
_ATAN_Q = (2.485846490142306297962e1, 1.650270098316988542046e2, 4.328810604912902668951e2,
           4.853903996359136964868e2, 1.945506571482613964425e2)
_ATAN_MOREBITS = 6.123233995736765886130e-17  # pi/4 - float(pi/4), twice


@numba.njit(inline="always")
def _atan_unit(t):
    """atan(t) for t in [0, 1]: above 0.66 by atan(t) = pi/4 + atan((t - 1) / (t + 1))."""
    base, extra = 0.0, 0.0
    if t > 0.66:
        base, extra = 0.25 * math.pi, 0.5 * _ATAN_MOREBITS
        t = (t - 1.0) / (t + 1.0)
    z = t * t
    p = (((_ATAN_P[0] * z + _ATAN_P[1]) * z + _ATAN_P[2]) * z + _ATAN_P[3]) * z + _ATAN_P[4]
    q = ((((z + _ATAN_Q[0]) * z + _ATAN_Q[1]) * z + _ATAN_Q[2]) * z + _ATAN_Q[3]) * z + _ATAN_Q[4]
    return base + (t * z * p / q + extra) + t


@numba.njit(cache=True)
def atan2_unit(y, x):
    """atan2(y, x) to within 2 ulp of libm's (the same signs and range (-pi, pi]), without its slow
    paths: the complete set converts 48 (cos, sin) pairs per call, where libm's atan2 measured
    about twice the time. Zeros, infinities and NaN go to libm."""
    ax, ay = abs(x), abs(y)
    if not (ax > 0.0 or ay > 0.0) or not (ax < math.inf and ay < math.inf):
        return math.atan2(y, x)
    r = 0.5 * math.pi - _atan_unit(ax / ay) if ay > ax else _atan_unit(ay / ax)
    if x < 0.0:
        r = math.pi - r
    return -r if (y < 0.0 or (y == 0.0 and math.copysign(1.0, y) < 0.0)) else r


@numba.njit(cache=True)
def store_angles(out, k, exact, cs, ss, prismatic, qs):
    """Answer k into out = (q_out (MAX, 6) or (MAX, 18), exact_out (MAX,)): its angles qs (the
    enumerator's atan2_unit of each (cos, sin), in [-pi, pi]) in q_out[k, :6] and, in a row of 18,
    the cosines and sines themselves in q_out[k, 6:12] and q_out[k, 12:18] (ik_all's raw answers:
    their FK is evaluated from them, without sine or cosine; a prismatic joint's entries are cs[i],
    ss[i] as given)."""
    if k >= CLOSED_FORM_MAX_ANSWERS:
        return
    q_out, exact_out = out
    for i in range(6):
        q_out[k, i] = qs[i]
    if q_out.shape[1] >= 18:
        for i in range(6):
            q_out[k, 6 + i] = cs[i]
            q_out[k, 12 + i] = ss[i]
    exact_out[k] = float(exact)



@numba.njit(cache=True)
def reverse_rows(work, count):
    """Joint order 6..1 -> 1..6 in each row (a family solved on the mirrored chain)."""
    for k in range(min(count, CLOSED_FORM_MAX_ANSWERS)):
        o = CLOSED_FORM_ROW * k
        for i in range(3):
            for base in (o, o + 6):
                a, b = work[base + i], work[base + 5 - i]
                work[base + i], work[base + 5 - i] = b, a


@numba.njit(cache=True)
def reverse_angles(q_out, count):
    """Joint order 6..1 -> 1..6 in each answer of q_out: the angles, and in a row of 18 whose
    cosines store_angles wrote (q_out[k, 6] not NaN) the cosines and sines too."""
    for k in range(min(count, CLOSED_FORM_MAX_ANSWERS)):
        trig = q_out.shape[1] >= 18 and q_out[k, 6] == q_out[k, 6]
        for base in (0, 6, 12):
            if base == 0 or trig:
                for i in range(3):
                    a, b = q_out[k, base + i], q_out[k, base + 5 - i]
                    q_out[k, base + i], q_out[k, base + 5 - i] = b, a


@numba.njit(cache=True)
def nearest_turn(t, q0, lower, upper, continuous):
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


@numba.njit(cache=True)
def cos_sin(x):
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


@numba.njit(cache=True)
def pick_nearest(work, count, q0, lower, upper, continuous, prismatic, q):
    """Write into q the stored answer nearest q0 whose every joint has a value within the limits,
    exact answers first; False when none has (q is then scratch). The distance of an answer is
    the sum over revolute joints of 1 - cos(q - q0) (monotone in each joint's distance modulo a
    turn: every turn of an answer is the same pose) and over prismatic joints of (q - q0)^2 / 2."""
    count = min(count, CLOSED_FORM_MAX_ANSWERS)
    a0, b0 = cos_sin(q0[0])  # q0's cosines and sines, once for all answers
    a1, b1 = cos_sin(q0[1])
    a2, b2 = cos_sin(q0[2])
    a3, b3 = cos_sin(q0[3])
    a4, b4 = cos_sin(q0[4])
    a5, b5 = cos_sin(q0[5])
    cos_q0 = (a0, a1, a2, a3, a4, a5)
    sin_q0 = (b0, b1, b2, b3, b4, b5)
    for k in range(count):
        o = CLOSED_FORM_ROW * k
        dist = 0.0
        for i in range(6):
            if (prismatic >> i) & 1:
                e = work[o + i] - q0[i]
                dist += 0.5 * e * e
            else:
                dist += 1.0 - (work[o + i] * cos_q0[i] + work[o + 6 + i] * sin_q0[i])
        work[o + 13] = dist
    for _ in range(count):
        pick = -1
        for k in range(count):
            o = CLOSED_FORM_ROW * k
            if work[o + 13] == work[o + 13]:
                if pick < 0:
                    pick = k
                else:
                    p = CLOSED_FORM_ROW * pick
                    if work[o + 12] > work[p + 12] or (work[o + 12] == work[p + 12] and work[o + 13] < work[p + 13]):
                        pick = k
        if pick < 0:
            return False
        o = CLOSED_FORM_ROW * pick
        inside = True
        for i in range(6):  # into q directly: no copy at the end
            if (prismatic >> i) & 1:
                v = work[o + i]
                q[i] = v if (continuous[i] or lower[i] <= v <= upper[i]) else math.nan
            else:
                q[i] = nearest_turn(atan2_unit(work[o + 6 + i], work[o + i]), q0[i], lower[i], upper[i],
                                    continuous[i])
            inside = inside and q[i] == q[i]
        if inside:
            return True
        work[o + 13] = math.nan  # tried: outside the limits
    return False
