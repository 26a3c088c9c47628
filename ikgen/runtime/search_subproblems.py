"""The subproblems the search families need beyond SP1: real roots of a polynomial of degree <= 4,
SP5 (three cones) and SP6 (four cones), jitted and allocation-free (tuples and scalars only).

Vectors are 3-tuples; rot(k, t) is the rotation by t about the unit axis k through the origin.
Numbering as in IK-Geo (Elias & Wen, arXiv:2211.05737):

    sp1: rot(k, t) p = q                                                          (one t)
    sp5: p0 + rot(k1, t1) p1 = rot(k2, t2) (p2 + rot(k3, t3) p3)                  (<= 4 triples)
    sp6: h1 . rot(k1, t1) p1 + h2 . rot(k2, t2) p2 = d1,
         h3 . rot(k3, t1) p3 + h4 . rot(k4, t2) p4 = d2                           (<= 4 pairs)

Both SP5 and SP6 end in a quartic; its real roots come from bracketing between the roots of its
derivative (a cubic, itself bracketed between the roots of a quadratic), each refined by
safeguarded Newton steps: no companion matrix, no complex arithmetic, and every real root of
odd multiplicity is found (a double root is kept when the polynomial touches zero there).
"""
from __future__ import annotations

import math

import numba

# the vector helpers are the closed forms' (one home); re-exported for the search modules
from ikgen.runtime.subproblems import add, cross, dot, neg, scale, sub
from ikgen.runtime.subproblems import rot as rot_cs
from ikgen.runtime.subproblems import sp1 as sp1_cs

_NAN = math.nan


@numba.njit(cache=True)
def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@numba.njit(cache=True)
def rot(k, t, p):
    """rot(k, t) p for the unit axis k (Rodrigues)."""
    return rot_cs(k, math.cos(t), math.sin(t), p)


@numba.njit(cache=True)
def sp1(p, q, k):
    """The angle t in (-pi, pi] that best turns p onto q about the unit axis k (exact when the
    parts of p and q normal to k have one length): subproblems.sp1 as an angle."""
    c, s = sp1_cs(k, p, q)
    return math.atan2(s, c)


# ---------------------------------------------------------------- polynomial roots

@numba.njit(cache=True)
def _horner(c4, c3, c2, c1, c0, x):
    return (((c4 * x + c3) * x + c2) * x + c1) * x + c0


@numba.njit(cache=True)
def _quadratic(a, b, c):
    """Real roots of a x^2 + b x + c (a != 0), ascending: (r0, r1, count)."""
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return _NAN, _NAN, 0
    sq = math.sqrt(disc)
    qq = -0.5 * (b + (sq if b >= 0.0 else -sq))
    if qq == 0.0:
        return 0.0, 0.0, 2
    r0, r1 = qq / a, c / qq
    if r0 > r1:
        r0, r1 = r1, r0
    return r0, r1, 2


@numba.njit(cache=True)
def _bracket(c4, c3, c2, c1, c0, lo, hi):
    """The root of the polynomial in [lo, hi], where it is monotone and changes sign: Newton steps
    kept inside the shrinking bracket, bisection when a step leaves it."""
    flo = _horner(c4, c3, c2, c1, c0, lo)
    x = 0.5 * (lo + hi)
    for _ in range(100):
        f = _horner(c4, c3, c2, c1, c0, x)
        # at the rounding level of the polynomial's value: no step can do better
        if abs(f) <= 2e-16 * _horner(abs(c4), abs(c3), abs(c2), abs(c1), abs(c0), abs(x)):
            return x
        if (f < 0.0) == (flo < 0.0):
            lo, flo = x, f
        else:
            hi = x
        d = ((4.0 * c4 * x + 3.0 * c3) * x + 2.0 * c2) * x + c1
        xn = x - f / d if d != 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * (1.0 + abs(x)) or hi - lo <= 1e-15 * (1.0 + abs(x)):
            return xn
        x = xn
    return x


@numba.njit(cache=True)
def _roots_between(c4, c3, c2, c1, c0, k0, k1, k2, nk, bound):
    """The real roots of the polynomial given its monotone pieces: critical points k0 < k1 < k2 (the
    first nk of them) within [-bound, bound]; a critical point where |p| is below its rounding
    level (1e-13 of the sum of its terms' magnitudes) is a double root."""
    out0, out1, out2, out3 = _NAN, _NAN, _NAN, _NAN
    count = 0
    left = -bound
    for i in range(nk + 1):
        right = bound if i == nk else (k0 if i == 0 else (k1 if i == 1 else k2))
        if right <= left:
            continue
        fl = _horner(c4, c3, c2, c1, c0, left)
        fr = _horner(c4, c3, c2, c1, c0, right)
        r = _NAN
        if fl == 0.0:
            r = left
        elif (fl < 0.0) != (fr < 0.0):
            r = _bracket(c4, c3, c2, c1, c0, left, right)
        elif i < nk and abs(fr) <= 1e-13 * _horner(abs(c4), abs(c3), abs(c2), abs(c1), abs(c0), abs(right)):
            r = right
        if r == r and (count == 0 or r != (out0 if count == 1 else (out1 if count == 2 else out2))):
            if count == 0:
                out0 = r
            elif count == 1:
                out1 = r
            elif count == 2:
                out2 = r
            elif count == 3:
                out3 = r
            count = min(count + 1, 4)
        left = right
    return out0, out1, out2, out3, count


@numba.njit(cache=True)
def poly_roots(c4, c3, c2, c1, c0):
    """The real roots of c4 x^4 + c3 x^3 + c2 x^2 + c1 x + c0, ascending: (r0, r1, r2, r3, count).
    A leading coefficient below 1e-13 of the largest counts as zero (the degree drops)."""
    big = max(abs(c4), abs(c3), abs(c2), abs(c1), abs(c0))
    if big == 0.0:
        return _NAN, _NAN, _NAN, _NAN, 0
    tiny = 1e-13 * big
    if abs(c4) > tiny:
        inv = 1.0 / c4
        a3, a2, a1, a0 = c3 * inv, c2 * inv, c1 * inv, c0 * inv
        # Fujiwara's bound on the roots' magnitudes (tighter than Cauchy's)
        bound = 2.0 * max(abs(a3), math.sqrt(abs(a2)), abs(a1) ** (1.0 / 3.0), (0.5 * abs(a0)) ** 0.25)
        # critical points: roots of 4 x^3 + 3 a3 x^2 + 2 a2 x + a1
        d2, d1, d0 = 0.75 * a3, 0.5 * a2, 0.25 * a1
        e0, e1, ne = _quadratic(3.0, 2.0 * d2, d1)
        cb = 2.0 * max(abs(d2), math.sqrt(abs(d1)), (0.5 * abs(d0)) ** (1.0 / 3.0))
        k0, k1, k2, _, nk = _roots_between(0.0, 1.0, d2, d1, d0, e0, e1, _NAN, ne, cb)
        return _roots_between(1.0, a3, a2, a1, a0, k0, k1, k2, nk, bound)
    if abs(c3) > tiny:
        inv = 1.0 / c3
        a2, a1, a0 = c2 * inv, c1 * inv, c0 * inv
        bound = 2.0 * max(abs(a2), math.sqrt(abs(a1)), (0.5 * abs(a0)) ** (1.0 / 3.0))
        e0, e1, ne = _quadratic(3.0, 2.0 * a2, a1)
        return _roots_between(0.0, 1.0, a2, a1, a0, e0, e1, _NAN, ne, bound)
    if abs(c2) > tiny:
        r0, r1, n = _quadratic(c2, c1, c0)
        return r0, r1, _NAN, _NAN, n
    if abs(c1) > tiny:
        return -c0 / c1, _NAN, _NAN, _NAN, 1
    return _NAN, _NAN, _NAN, _NAN, 0


# ---------------------------------------------------------------- SP5: three cones

@numba.njit(cache=True)
def _cone_polynomials(p0, k, p, ps, k2):
    """|A x + ps|^2 on the circle's points at height H along k2 as -H^2 + P(H) +- sqrt(R(H)):
    P = (P1, P0) linear, R = (R2, R1, R0) quadratic (IK-Geo's cone polynomials)."""
    kxk2 = cross(k, k2)
    kxkxk2 = cross(k, kxk2)
    nk2 = dot(kxk2, kxk2)
    kxp = cross(k, p)
    nkp = dot(kxp, kxp)
    delta = dot(k2, ps)
    alpha = dot(p0, kxkxk2) / nk2
    beta = dot(p0, kxk2) / nk2
    b2 = 4.0 * beta * beta
    return (-2.0 * alpha, nkp + dot(ps, ps) + 2.0 * alpha * delta,
            -b2, b2 * 2.0 * delta, b2 * (nkp * nk2 - delta * delta))


@numba.njit(cache=True)
def _circle_at_height(a, kxp, kkxp, ps, height, sign):
    """(sin t, cos t, point) of the circle ps + A (sin t, cos t), A = [k x p, -k x (k x p)], whose
    height along k2 is ``height``, on the side ``sign``; (nan, nan, .) when none reaches it."""
    na = a[0] * a[0] + a[1] * a[1]
    rad = na - height * height
    if rad < 0.0:
        if rad < -1e-10 * na:
            return _NAN, _NAN, ps
        rad = 0.0
    root = math.sqrt(rad)
    s = (a[0] * height + sign * a[1] * root) / na
    c = (a[1] * height - sign * a[0] * root) / na
    pt = (ps[0] + s * kxp[0] + c * kkxp[0], ps[1] + s * kxp[1] + c * kkxp[1], ps[2] + s * kxp[2] + c * kkxp[2])
    return s, c, pt


@numba.njit(cache=True)
def sp5(p0, p1, p2, p3, k1, k2, k3):
    """The triples (t1, t2, t3) with p0 + rot(k1, t1) p1 = rot(k2, t2) (p2 + rot(k3, t3) p3):
    (t1 tuple(4), t2 tuple(4), t3 tuple(4), count <= 4), ordered by the height of the meeting point
    along k2 and then by branch. Needs k1 and k3 not parallel to k2. Approximate matches (the two
    circles' radii equal to 1e-6 of the arm's size) are kept: the search families refine them."""
    p1s = add(p0, scale(dot(k1, p1), k1))
    p3s = add(p2, scale(dot(k3, p3), k3))
    d1 = dot(k2, p1s)
    d3 = dot(k2, p3s)
    P11, P10, R12, R11, R10 = _cone_polynomials(p0, k1, p1, p1s, k2)
    P31, P30, R32, R31, R30 = _cone_polynomials(p2, k3, p3, p3s, k2)
    a1, a0 = P11 - P31, P10 - P30  # P13 = P1 - P3
    s2, s1, s0 = a1 * a1, 2.0 * a1 * a0, a0 * a0  # P13^2
    r2, r1, r0 = R32 - R12 - s2, R31 - R11 - s1, R30 - R10 - s0  # RHS = R3 - R1 - P13^2
    # EQN = RHS^2 - 4 P13^2 R1
    e4 = r2 * r2 - 4.0 * s2 * R12
    e3 = 2.0 * r2 * r1 - 4.0 * (s2 * R11 + s1 * R12)
    e2 = r1 * r1 + 2.0 * r2 * r0 - 4.0 * (s2 * R10 + s1 * R11 + s0 * R12)
    e1 = 2.0 * r1 * r0 - 4.0 * (s1 * R10 + s0 * R11)
    e0 = r0 * r0 - 4.0 * s0 * R10
    h0, h1, h2, h3, nh = poly_roots(e4, e3, e2, e1, e0)
    kxp1 = cross(k1, p1)
    kkxp1 = neg(cross(k1, kxp1))
    kxp3 = cross(k3, p3)
    kkxp3 = neg(cross(k3, kxp3))
    A1k2 = (dot(kxp1, k2), dot(kkxp1, k2))
    A3k2 = (dot(kxp3, k2), dot(kkxp3, k2))
    size = 1.0 + norm(p0) + norm(p1) + norm(p2) + norm(p3)
    t1a, t1b, t1c, t1d = _NAN, _NAN, _NAN, _NAN
    t2a, t2b, t2c, t2d = _NAN, _NAN, _NAN, _NAN
    t3a, t3b, t3c, t3d = _NAN, _NAN, _NAN, _NAN
    count = 0
    for ih in range(nh):
        H = h0 if ih == 0 else (h1 if ih == 1 else (h2 if ih == 2 else h3))
        for sg in range(4):
            sign1 = 1.0 if sg < 2 else -1.0
            sign3 = 1.0 if sg % 2 == 0 else -1.0
            sa, ca, v1 = _circle_at_height(A1k2, kxp1, kkxp1, p1s, H - d1, sign1)
            sb, cb, v3 = _circle_at_height(A3k2, kxp3, kkxp3, p3s, H - d3, sign3)
            if sa != sa or sb != sb or count >= 4:
                continue
            w1 = sub(v1, scale(H, k2))
            w3 = sub(v3, scale(H, k2))
            if abs(norm(w1) - norm(w3)) >= 1e-6 * size:
                continue
            x1, x2, x3 = math.atan2(sa, ca), sp1(v3, v1, k2), math.atan2(sb, cb)
            if count == 0:
                t1a, t2a, t3a = x1, x2, x3
            elif count == 1:
                t1b, t2b, t3b = x1, x2, x3
            elif count == 2:
                t1c, t2c, t3c = x1, x2, x3
            else:
                t1d, t2d, t3d = x1, x2, x3
            count += 1
    return (t1a, t1b, t1c, t1d), (t2a, t2b, t2c, t2d), (t3a, t3b, t3c, t3d), count


# ---------------------------------------------------------------- SP6: four cones

@numba.njit(cache=True)
def _cone_row(h, k, p):
    """h . rot(k, t) p = c0 + A cos t + B sin t: (c0, A, B)."""
    hk, kp = dot(h, k), dot(k, p)
    return kp * hk, dot(h, p) - kp * hk, dot(h, cross(k, p))


@numba.njit(cache=True)
def sp6(h1, h2, h3, h4, k1, k2, k3, k4, p1, p2, p3, p4, d1, d2):
    """The pairs (t1, t2) with h1 . rot(k1, t1) p1 + h2 . rot(k2, t2) p2 = d1 and
    h3 . rot(k3, t1) p3 + h4 . rot(k4, t2) p4 = d2: (t1 tuple(4), t2 tuple(4), count <= 4).

    With x = (cos t1, sin t1) and y = (cos t2, sin t2) the two equations are linear: B y = d - A x.
    Solving for the better-conditioned unknown (y from x when |det B| >= |det A|) gives it affine
    in the other, u + W x, and |y| = 1 becomes a conic in x; x = ((1 - s^2), 2 s) / (1 + s^2) makes
    it a quartic in s = tan(t1 / 2) (t1 = pi, s = infinity, is checked directly)."""
    q1, A11, A12 = _cone_row(h1, k1, p1)
    q2, B11, B12 = _cone_row(h2, k2, p2)
    q3, A21, A22 = _cone_row(h3, k3, p3)
    q4, B21, B22 = _cone_row(h4, k4, p4)
    r1, r2 = d1 - q1 - q2, d2 - q3 - q4
    det_a = A11 * A22 - A12 * A21
    det_b = B11 * B22 - B12 * B21
    swap = abs(det_a) > abs(det_b)
    if swap:  # solve x from y instead
        A11, A12, A21, A22, B11, B12, B21, B22 = B11, B12, B21, B22, A11, A12, A21, A22
        det_b = det_a
    if abs(det_b) < 1e-14 * (1.0 + abs(B11) + abs(B12) + abs(B21) + abs(B22)) ** 2:
        return (_NAN, _NAN, _NAN, _NAN), (_NAN, _NAN, _NAN, _NAN), 0
    inv = 1.0 / det_b
    # y = B^-1 (r - A x) = u + W x
    u0, u1 = (B22 * r1 - B12 * r2) * inv, (-B21 * r1 + B11 * r2) * inv
    W00, W01 = -(B22 * A11 - B12 * A21) * inv, -(B22 * A12 - B12 * A22) * inv
    W10, W11 = -(-B21 * A11 + B11 * A21) * inv, -(-B21 * A12 + B11 * A22) * inv
    # |u + W x|^2 - 1 = w11 c^2 + 2 w12 c s + w22 s^2 + 2 v1 c + 2 v2 s + k0
    w11 = W00 * W00 + W10 * W10
    w12 = W00 * W01 + W10 * W11
    w22 = W01 * W01 + W11 * W11
    v1 = u0 * W00 + u1 * W10
    v2 = u0 * W01 + u1 * W11
    k0 = u0 * u0 + u1 * u1 - 1.0
    c4 = w11 - 2.0 * v1 + k0
    c3 = 4.0 * (v2 - w12)
    c2 = 2.0 * (2.0 * w22 - w11 + k0)
    c1 = 4.0 * (w12 + v2)
    c0 = w11 + 2.0 * v1 + k0
    s0, s1, s2, s3, ns = poly_roots(c4, c3, c2, c1, c0)
    xa, xb, xc, xd = _NAN, _NAN, _NAN, _NAN
    ya, yb, yc, yd = _NAN, _NAN, _NAN, _NAN
    count = 0
    scale_c = 1.0 + abs(w11) + abs(w22) + abs(v1) + abs(v2) + abs(k0)
    extra = abs(c4) <= 1e-9 * scale_c  # the quartic's degree dropped: t1 = pi may be a root
    for i in range(ns + (1 if extra else 0)):
        if i < ns:
            s = s0 if i == 0 else (s1 if i == 1 else (s2 if i == 2 else s3))
            den = 1.0 / (1.0 + s * s)
            c, sn = (1.0 - s * s) * den, 2.0 * s * den
        else:
            c, sn = -1.0, 0.0
        y0, y1 = u0 + W00 * c + W01 * sn, u1 + W10 * c + W11 * sn
        ny = math.sqrt(y0 * y0 + y1 * y1)
        if abs(ny - 1.0) > 1e-6 or count >= 4:
            continue
        tx, ty = math.atan2(sn, c), math.atan2(y1, y0)
        if swap:
            tx, ty = ty, tx
        if count == 0:
            xa, ya = tx, ty
        elif count == 1:
            xb, yb = tx, ty
        elif count == 2:
            xc, yc = tx, ty
        else:
            xd, yd = tx, ty
        count += 1
    return (xa, xb, xc, xd), (ya, yb, yc, yd), count
