"""The jitted part of ``ik_all``: every answer of one target in one call, nothing allocated.

A generated module's ``all_into`` inlines :func:`all_solutions` with its own kernels and its
``solve_into`` (one more compiled call of the loop it already has: no second copy of the loop to
compile), so one compiled call per target does all of it; ``all_locked_into`` is the same with the
loop inlined within other limits (a locked joint: lower = upper), compiled on first use:

1. the candidates: on an arm with a classified closed form and a full-pose target, each raw
   answer of the family's ``<family>_all`` (moved a turn into the limits when one is needed),
   but for the least-squares ones of a branch out of reach (flag -1.0, closed_form_pick);
   otherwise ``attempts`` starts drawn uniformly within the limits (splitmix64 from the seed);
2. each candidate polished and confirmed by the loop (one DLS start, ``ip_each``): only an
   answer whose own FK meets the target within tol and which lies within the limits is kept
   (a closed form exact only to ~1e-10 is made exact to the solve's tolerance this way);
3. de-duplicated (revolute joints compared modulo a turn), each answer's Jacobian tested for
   rank loss (a singular answer stands for a continuum of answers);
4. when nothing was found, one ordinary solve from q0 (``params_full``, ``ip_full``: restarts,
   start table, closed-form start): a target ``ik`` solves never yields an empty set;
5. expanded over the turns of joints that span more than one (every turn-equivalent value
   with ``turns``, else the one nearest q0, or nearest 0 without q0), then sorted by the
   distance to q0 (``metric``), ties and the no-q0 case in lexicographic order of q.

Packed arguments:
    aparams float64[8]: attempts, distinct_tol, turns (0/1), have_q0 (0/1), metric (0 max,
                        1 l2, 2 weighted max with metric_w), use the closed form (0/1), spare
    base    float64[B, n], base_meta float64[B, 8]: room for the distinct answers (B >= attempts + 1
                        and >= layout.CLOSED_FORM_MAX_ANSWERS + 1)
    q_out   float64[C, n], meta float64[C, 8]: the answers and, per answer: distance to q0, error,
                        exact flag of its closed-form candidate (0 for sampled ones), iterations,
                        singular flag (0/1), index of its distinct answer, position and
                        orientation error
    summary float64[8 + 2 n + n * n]: out [complete (the closed form was used, no answer is
                        singular and ik's fallback found nothing it missed; a raw answer of a branch
                        out of reach is least squares and is not confirmed: the set lacks nothing),
                        singular, candidates, distinct answers, answers written (min(count, C)),
                        closed form used]; then scratch
    raw_q   float64[R, 3 n], raw_exact float64[R]: room for the closed form's raw answers: per row
                        the angles, then (where the family's store wrote them; else NaN in the
                        first) each joint's cosine and sine, which the confirmation's FK reads
Returns the number of answers (more than C means q_out was too small: call again with room).
"""
from __future__ import annotations

import math

import numba

from ikgen.runtime._numba_ext import floats_at
from ikgen.runtime.angles import TWO_PI
from ikgen.runtime.codes import CONVERGED, MAX_ITER
from ikgen.runtime.joint_space import rand, rng_state, wrap_angle
from ikgen.runtime.layout import ALL_AT_IPARAMS as AT_IPARAMS  # noqa: F401  (the generated all_at reads it)
from ikgen.runtime.layout import (ALL_CANDIDATES_SHIFT, ALL_CLOSED_FORM, ALL_COMPLETE, ALL_SINGULAR,
                                  ALL_TARGET_ROOM, CLOSED_FORM_MAX_ANSWERS, all_summary_size)

# an answer whose Jacobian's smallest pivot (full pivoting) is below this times its largest
# entry is singular: near it, a continuum of configurations meets the target within tol
SINGULAR_PIVOT = 1e-6
_LEX_TOL = 1e-9  # joint values closer than this count as equal in the lexicographic order


@numba.njit(cache=True)
def _into_limits(t, lower, upper, continuous, revolute):
    """The value t + 2 pi j within [lower, upper] nearest t (t itself when within); NaN when
    no turn of t lies within. Prismatic joints: t when within, else NaN."""
    if continuous:
        return wrap_angle(t)
    if lower <= t <= upper:
        return t
    if not revolute:
        return math.nan
    v = t + TWO_PI * math.ceil((lower - t) / TWO_PI) if t < lower else t - TWO_PI * math.ceil((t - upper) / TWO_PI)
    if lower <= v <= upper:
        return v
    return math.nan


@numba.njit(cache=True)
def _same(a, b, n, revolute, tol):
    for i in range(n):
        d = a[i] - b[i]
        if revolute[i]:
            d = wrap_angle(d)
        if abs(d) > tol:
            return False
    return True


@numba.njit(inline="always")
def _det_clears(det, n, big, frob):
    """|det J| bounds J's smallest singular value from below, s_min >= |det J| / |J|_F^(n - 1)
    (frob = |J|_F^2), and every pivot of full pivoting is at least s_min / n (it is the largest
    entry of a Schur complement of J, whose smallest singular value is at least J's): True when
    that bound clears _singular's threshold twice over, a proof that its test passes."""
    # |det| >= 2 n SINGULAR_PIVOT big |J|_F^(n - 1), squared (no square root or pow)
    bound = 2.0 * n * SINGULAR_PIVOT * big
    rhs = bound * bound
    for _ in range(n - 1):
        rhs *= frob
    return det * det >= rhs


@numba.njit(cache=True)
def _clearly_regular(work, n, big, frob):
    """_det_clears with det J by elimination with partial pivoting, for J (n, n) copied row-major
    into work (which this overwrites), its largest entry big and |J|_F^2 frob; False says nothing
    (the full test decides)."""
    det = 1.0
    for k in range(n):
        pr, pv = k, abs(work[k * n + k])
        for r in range(k + 1, n):
            if abs(work[r * n + k]) > pv:
                pr, pv = r, abs(work[r * n + k])
        if pv == 0.0:
            return False
        if pr != k:
            for c in range(k, n):
                work[k * n + c], work[pr * n + c] = work[pr * n + c], work[k * n + c]
        piv = work[k * n + k]
        det *= piv
        inv = 1.0 / piv
        for r in range(k + 1, n):
            f = work[r * n + k] * inv
            for c in range(k + 1, n):
                work[r * n + c] -= f * work[k * n + c]
    return _det_clears(det, n, big, frob)


@numba.njit(inline="always")
def _det3(a, b, c):
    """det [a b c] of three 3-vectors (tuples): a . (b x c)."""
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))


@numba.njit(inline="always")
def _linear_about(J, i, dx, dy, dz):
    """Column i's linear part about the point p + d: v_i + w_i x d (J's v about p)."""
    wx, wy, wz = J[3, i], J[4, i], J[5, i]
    return J[0, i] + (wy * dz - wz * dy), J[1, i] + (wz * dx - wx * dz), J[2, i] + (wx * dy - wy * dx)


@numba.njit(inline="always")
def _angular(J, i):
    return J[3, i], J[4, i], J[5, i]


@numba.njit(cache=True)
def wrist_det(J, F, wrist):
    """det J for a 6-joint pose arm whose axes first .. first + count - 1 meet in one point c:
    three at the tool end (a spherical wrist: first 3) or at the base (first 0), or two (first 4 at
    the tool end, 0 at the base). wrist: float64[6] = first, count, 1.0 when c is fixed in the tool
    frame (the tool-end joints) else 0.0, c in that frame (the generated module's JACOBIAN_WRIST).
    J (6, 6) [v; w] with v about the tool point p of F (4, 4), the pose J was evaluated at. About c
    the linear parts of those columns vanish, so the Laplace expansion along the three linear rows
    has one term (count 3) or four (count 2) of two 3x3 determinants each, with no pivoting."""
    first, count = int(wrist[0]), int(wrist[1])
    if wrist[2] != 0.0:  # d = c - p = R c_tool
        dx = F[0, 0] * wrist[3] + F[0, 1] * wrist[4] + F[0, 2] * wrist[5]
        dy = F[1, 0] * wrist[3] + F[1, 1] * wrist[4] + F[1, 2] * wrist[5]
        dz = F[2, 0] * wrist[3] + F[2, 1] * wrist[4] + F[2, 2] * wrist[5]
    else:
        dx, dy, dz = wrist[3] - F[0, 3], wrist[4] - F[1, 3], wrist[5] - F[2, 3]
    if count == 3:
        if first == 3:
            return (_det3(_linear_about(J, 0, dx, dy, dz), _linear_about(J, 1, dx, dy, dz),
                          _linear_about(J, 2, dx, dy, dz)) * _det3(_angular(J, 3), _angular(J, 4), _angular(J, 5)))
        return -(_det3(_linear_about(J, 3, dx, dy, dz), _linear_about(J, 4, dx, dy, dz),
                       _linear_about(J, 5, dx, dy, dz)) * _det3(_angular(J, 0), _angular(J, 1), _angular(J, 2)))
    # two meeting axes: the linear minors of three of the other four columns, signs (-1)^(6 + their
    # 1-based column numbers' sum), times the angular minor of the fourth and the two
    if first == 4:
        v0, v1, v2, v3 = (_linear_about(J, 0, dx, dy, dz), _linear_about(J, 1, dx, dy, dz),
                          _linear_about(J, 2, dx, dy, dz), _linear_about(J, 3, dx, dy, dz))
        w4, w5 = _angular(J, 4), _angular(J, 5)
        return (-_det3(v1, v2, v3) * _det3(_angular(J, 0), w4, w5) + _det3(v0, v2, v3) * _det3(_angular(J, 1), w4, w5)
                - _det3(v0, v1, v3) * _det3(_angular(J, 2), w4, w5) + _det3(v0, v1, v2) * _det3(_angular(J, 3), w4, w5))
    v2, v3, v4, v5 = (_linear_about(J, 2, dx, dy, dz), _linear_about(J, 3, dx, dy, dz),
                      _linear_about(J, 4, dx, dy, dz), _linear_about(J, 5, dx, dy, dz))
    w0, w1 = _angular(J, 0), _angular(J, 1)
    return (-_det3(v3, v4, v5) * _det3(w0, w1, _angular(J, 2)) + _det3(v2, v4, v5) * _det3(w0, w1, _angular(J, 3))
            - _det3(v2, v3, v5) * _det3(w0, w1, _angular(J, 4)) + _det3(v2, v3, v4) * _det3(w0, w1, _angular(J, 5)))


@numba.njit(cache=True)
def _singular(J, F, m, n, work, lower, upper, wrist):
    """Does J (m, n) lose rank in the columns of the joints that move (a locked joint, lower ==
    upper, is left out), when they are m? Gaussian elimination with full pivoting on a copy of
    those columns in work (m * m): the smallest pivot against the largest entry. For a square J
    without a locked joint a cheaper proof that it does not comes first, which settles most
    answers: det J from the meeting axes (wrist_det; wrist[1] > 0), else by partial pivoting
    (_clearly_regular). F: the pose J was evaluated at (wrist_det). Redundant arms (more moving
    joints than task rows): never."""
    free = 0
    for c in range(n):
        if lower[c] != upper[c]:
            free += 1
    if free != m:
        return False
    big = 0.0
    if free == n:  # every joint moves: the copy, the largest entry and |J|_F^2 in one pass
        frob = 0.0
        for r in range(n):
            for c in range(n):
                v = J[r, c]
                work[r * n + c] = v
                big = max(big, abs(v))
                frob += v * v
        if big == 0.0:
            return True
        if (_det_clears(wrist_det(J, F, wrist), n, big, frob) if wrist[1] > 0.0
                else _clearly_regular(work, n, big, frob)):
            return False
    else:
        for r in range(m):
            for c in range(n):
                if lower[c] != upper[c]:
                    big = max(big, abs(J[r, c]))
        if big == 0.0:
            return True
    for r in range(m):
        k = 0
        for c in range(n):
            if lower[c] != upper[c]:
                work[r * m + k] = J[r, c]
                k += 1
    n = m
    for k in range(n):
        pr, pc, pv = k, k, -1.0
        for r in range(k, n):
            for c in range(k, n):
                if abs(work[r * n + c]) > pv:
                    pr, pc, pv = r, c, abs(work[r * n + c])
        if pv < SINGULAR_PIVOT * big:
            return True
        for c in range(n):  # rows k <-> pr
            work[k * n + c], work[pr * n + c] = work[pr * n + c], work[k * n + c]
        for r in range(n):  # columns k <-> pc
            work[r * n + k], work[r * n + pc] = work[r * n + pc], work[r * n + k]
        piv = work[k * n + k]
        for r in range(k + 1, n):
            f = work[r * n + k] / piv
            for c in range(k, n):
                work[r * n + c] -= f * work[k * n + c]
    return False


@numba.njit(cache=True)
def _keep(q, info, exact, singular, base, base_meta, count, n, revolute, tol):
    """Add answer q to the distinct answers unless one equals it (modulo turns); the count."""
    for k in range(count):
        if _same(base[k], q, n, revolute, tol):
            return count
    if count >= base.shape[0]:
        return count
    for i in range(n):
        base[count, i] = q[i]
    base_meta[count, 0] = 0.0
    base_meta[count, 1] = info[3]
    base_meta[count, 2] = exact
    base_meta[count, 3] = info[1]
    base_meta[count, 4] = 1.0 if singular else 0.0
    base_meta[count, 5] = count
    base_meta[count, 6] = info[4]
    base_meta[count, 7] = info[5]
    return count + 1


@numba.njit(cache=True)
def _distance(q, q0, n, continuous, metric, metric_w):
    """The documented distance of q to q0: the largest single-joint move (metric 0), the
    Euclidean norm of the moves (1) or the largest weighted move max_i w_i |q_i - q0_i| (2);
    continuous joints move the short way round."""
    d = 0.0
    for i in range(n):
        x = q[i] - q0[i]
        if continuous[i]:
            x = wrap_angle(x)
        x = abs(x)
        if metric == 1:
            d += x * x
        elif metric == 2:
            d = max(d, metric_w[i] * x)
        else:
            d = max(d, x)
    return math.sqrt(d) if metric == 1 else d


@numba.njit(inline="always")
def _before(tmp_q, tmp_m, q_out, meta, j, n):
    """The row held in (tmp_q, tmp_m) sorts before row j: smaller distance, then lexicographic q
    (rows indexed in place: a row view per comparison cost more than the sort's arithmetic)."""
    if tmp_m[0] != meta[j, 0]:
        return tmp_m[0] < meta[j, 0]
    for i in range(n):
        if abs(tmp_q[i] - q_out[j, i]) > _LEX_TOL:
            return tmp_q[i] < q_out[j, i]
    return False


@numba.njit(cache=True)
def _sort(q_out, meta, count, n, tmp_q, tmp_m):
    """Insertion sort of the first count rows (a few answers; turns=True: a few hundred)."""
    for k in range(1, count):
        if not _before_row(q_out, meta, k, k - 1, n):
            continue  # already in place (most rows: the answers come nearly sorted)
        for i in range(n):
            tmp_q[i] = q_out[k, i]
        for c in range(8):
            tmp_m[c] = meta[k, c]
        j = k - 1
        while j >= 0 and _before(tmp_q, tmp_m, q_out, meta, j, n):
            for i in range(n):
                q_out[j + 1, i] = q_out[j, i]
            for c in range(8):
                meta[j + 1, c] = meta[j, c]
            j -= 1
        for i in range(n):
            q_out[j + 1, i] = tmp_q[i]
        for c in range(8):
            meta[j + 1, c] = tmp_m[c]


@numba.njit(cache=True)
def _sort_indexed(q_out, meta, count, n, order, spare_q, spare_m):
    """_sort's order by an insertion sort of row indices (order: float64[>= count]), then each row
    moved once through the spare rows (>= count of them): the same stable order, without a row
    move per shift (the UR5's 7 answers: ~0.5 us in place)."""
    for k in range(count):
        order[k] = k
    for k in range(1, count):
        v = order[k]
        j = k - 1
        while j >= 0 and _before_row(q_out, meta, int(v), int(order[j]), n):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = v
    for k in range(count):
        r = int(order[k])
        for i in range(n):
            spare_q[k, i] = q_out[r, i]
        for c in range(8):
            spare_m[k, c] = meta[r, c]
    for k in range(count):
        for i in range(n):
            q_out[k, i] = spare_q[k, i]
        for c in range(8):
            meta[k, c] = spare_m[k, c]


@numba.njit(inline="always")
def _before_row(q_out, meta, a, b, n):
    """Row a sorts before row b (as _before, both in place)."""
    if meta[a, 0] != meta[b, 0]:
        return meta[a, 0] < meta[b, 0]
    for i in range(n):
        if abs(q_out[a, i] - q_out[b, i]) > _LEX_TOL:
            return q_out[a, i] < q_out[b, i]
    return False


@numba.njit(cache=True)
def _expand(base, base_meta, count, n, lower, upper, continuous, revolute, turns, have_q0, q0, q_out, meta,
            first, counts, cur):
    """Write every answer's turn-equivalent values within the limits into q_out (all of them
    with turns, else the one nearest q0, or nearest 0 without q0); the number of rows they
    need (rows beyond q_out's are counted, not written)."""
    cap = q_out.shape[0]
    rows = 0
    for k in range(count):
        combos = 1
        for i in range(n):
            t = base[k, i]
            if continuous[i] or not revolute[i]:
                first[i] = t
                counts[i] = 1.0
                continue
            lo = t - TWO_PI * math.floor((t - lower[i]) / TWO_PI)  # the smallest turn >= lower
            if lo < lower[i]:
                lo += TWO_PI
            c = 0
            v = lo
            while v <= upper[i] + 1e-12:
                c += 1
                v += TWO_PI
            if c == 0:  # on a limit to rounding: keep the polished value
                lo, c = t, 1
            if not turns:
                ref = q0[i] if have_q0 else 0.0
                j = min(max(math.floor((ref - lo) / TWO_PI + 0.5), 0.0), c - 1.0)
                lo, c = lo + TWO_PI * j, 1
            first[i] = lo
            counts[i] = c
            combos *= c
        for i in range(n):
            cur[i] = 0.0
        for _ in range(combos):
            if rows < cap:
                for i in range(n):
                    q_out[rows, i] = first[i] + TWO_PI * cur[i] if counts[i] > 1.0 or turns else first[i]
                for c in range(8):
                    meta[rows, c] = base_meta[k, c]
            rows += 1
            for i in range(n):  # odometer over the joints' turns
                cur[i] += 1.0
                if cur[i] < counts[i]:
                    break
                cur[i] = 0.0
    return rows


@numba.njit(inline="always")  # inlined into each generated all_into: the kernels become static calls
def all_solutions(solve, confirm, closed_form_all, arm, target, q0, params, params_full, ip_each, ip_full, aparams,
                  metric_w, J, F, ws, hist, buffers):
    """Every answer of target; see the module docstring for the arguments. solve(target, q0, params,
    iparams, q_out, ws, hist, lower, upper, continuous): one solve of the loop within those limits,
    its info vector in ws[0:8], its task value in F and its Jacobian in J, views of ws (the module's
    solve_into, or the loop inlined with other limits for a locked joint). confirm(target, q, trig, params,
    iparams, ws) -> error: one FK and Jacobian evaluation at q (from the raw answer's cosines and
    sines in trig, its row of raw_q, where the family wrote them) and the loop's error measure there;
    below tol, ws[0:8], F and J are as the loop leaves them after confirming q without an
    iteration, and the loop is not called (a closed-form root within the limits is most often exact
    to rounding). arm: (n, m, lower, upper, continuous, revolute, closed_form_geometry, wrist), wrist
    the module's JACOBIAN_WRIST (wrist_det; count 0: none)."""
    n, m, lower, upper, continuous, revolute, closed_form_geometry, wrist = arm
    raw_q, raw_exact, base, base_meta, q_out, meta, summary = buffers
    info = ws[0:8]
    tol = params[0]
    weights = params[4:4 + m]
    attempts = int(aparams[0])
    same_tol = max(aparams[1], 10.0 * tol)
    turns = aparams[2] != 0.0
    have_q0 = aparams[3] != 0.0
    metric = int(aparams[4])
    start = summary[8:8 + n]
    spare = summary[8 + n:8 + 2 * n]
    work = summary[8 + 2 * n:]
    full = True
    for r in range(m):
        full = full and weights[r] > 0.0
    use_closed_form = aparams[5] != 0.0 and full
    count = 0
    candidates = 0
    missed = False  # the closed form missed an answer ik's own solve found
    singular = False
    if use_closed_form:
        for k in range(raw_q.shape[0]):
            raw_q[k, n] = math.nan  # no cosines yet: a family that does not write them leaves it so
    raw = closed_form_all(closed_form_geometry, target, raw_q, raw_exact) if use_closed_form else 0
    starts = raw if use_closed_form else attempts
    rng = rng_state(ip_each[3])
    # one call site of the loop (inlined: each more would compile the whole loop again): the
    # candidates, then (only when none was confirmed) ik's own solve from q0
    for k in range(starts + 1):
        p, ip, exact = params, ip_each, 0.0
        if k == starts:
            if count > 0:
                break
            p, ip = params_full, ip_full
            for i in range(n):
                start[i] = q0[i]
        elif use_closed_form:
            exact = raw_exact[k]
            if exact < 0.0:  # least squares of a branch out of reach: no polish confirms it
                continue
            inside = True
            for i in range(n):
                start[i] = _into_limits(raw_q[k, i], lower[i], upper[i], continuous[i], revolute[i])
                inside = inside and start[i] == start[i]
            if not inside:
                continue
        else:
            for i in range(n):
                u, rng = rand(rng)
                start[i] = lower[i] + u * (upper[i] - lower[i])
                if continuous[i]:
                    start[i] = wrap_angle(start[i])
        candidates += 1
        if use_closed_form and k < starts:  # within the limits already (_into_limits)
            miss = confirm(target, start, raw_q[k], p, ip, ws)
            if miss < tol:
                for i in range(n):
                    spare[i] = start[i]
            else:  # polished by the loop (a least-squares root, too: at a wrist-singular target the
                # family flags the aligned branch so, and the loop takes it onto the continuum)
                solve(target, start, p, ip, spare, ws, hist, lower, upper, continuous)
        else:
            solve(target, start, p, ip, spare, ws, hist, lower, upper, continuous)
        if info[0] == CONVERGED:  # J: the loop's last evaluation, at the answer it confirmed
            s = _singular(J, F, m, n, work, lower, upper, wrist)
            singular = singular or s
            count = _keep(spare, info, exact, s, base, base_meta, count, n, revolute, same_tol)
            missed = k == starts
    # first / counts / cur of the expansion: three n-vectors of the scratch
    rows = _expand(base, base_meta, count, n, lower, upper, continuous, revolute, turns, have_q0, q0, q_out, meta,
                   work[0:n], work[n:2 * n], work[2 * n:3 * n])
    written = min(rows, q_out.shape[0])
    for k in range(written):
        meta[k, 0] = _distance(q_out[k], q0, n, continuous, metric, metric_w) if have_q0 else 0.0
    if written <= work.shape[0] and written <= base.shape[0]:  # the distinct answers are expanded: base is spare
        _sort_indexed(q_out, meta, written, n, work, base, base_meta)
    else:  # many turns (turns=True): in place
        _sort(q_out, meta, written, n, start, work[0:8])
    summary[0] = 1.0 if (use_closed_form and not missed and not singular) else 0.0
    summary[1] = 1.0 if singular else 0.0
    summary[2] = candidates
    summary[3] = count
    summary[4] = written
    summary[5] = 1.0 if use_closed_form else 0.0
    return rows


summary_size = all_summary_size  # float64 entries of all_solutions' summary (8 outputs, then scratch)


@numba.njit(inline="always")
def confirmed(info, tol, err, pos, rot):
    """A candidate's first evaluation: err (inf when not finite). When it meets tol, the info vector
    the loop writes for a start confirmed without an iteration (converged, 0 iterations and
    restarts, its errors, no history row, one evaluation); else status max_iter."""
    if not err < tol:
        info[0] = MAX_ITER
        return err if not math.isnan(err) else math.inf
    info[0] = CONVERGED
    info[1] = 0.0
    info[2] = 0.0
    info[3] = err
    info[4] = pos
    info[5] = rot
    info[6] = 0.0
    info[7] = 1.0
    return err


# all_at's arrays by address (layout.py: ALL_AT_IPARAMS, all_settings_size, all_buffers_size)
@numba.njit(inline="always")
def settings_at(address, n, m):
    """(lower, upper, params, params_full, aparams, metric_w): views of all_at's settings."""
    lower = floats_at(address, n)
    upper = floats_at(address + 8 * n, n)
    o = address + 16 * n
    params = floats_at(o, 4 + m)
    o += 8 * (4 + m)
    params_full = floats_at(o, 4 + m)
    o += 8 * (4 + m)
    aparams = floats_at(o, 8)
    return lower, upper, params, params_full, aparams, floats_at(o + 64, n)


@numba.njit(inline="always")
def buffers_at(address, ws_size, n, base_rows, rows):
    """(ws, raw_q, raw_exact, base, base_meta, q_out, meta, summary): views of all_at's buffers."""
    R = CLOSED_FORM_MAX_ANSWERS
    ws = floats_at(address, ws_size)
    o = address + 8 * ws_size
    raw_q = floats_at(o, (R, 3 * n))
    o += 24 * R * n
    raw_exact = floats_at(o, R)
    o += 8 * R
    base = floats_at(o, (base_rows, n))
    o += 8 * base_rows * n
    base_meta = floats_at(o, (base_rows, 8))
    o += 64 * base_rows
    q_out = floats_at(o, (rows, n))
    o += 8 * rows * n
    meta = floats_at(o, (rows, 8))
    o += 64 * rows
    return ws, raw_q, raw_exact, base, base_meta, q_out, meta, floats_at(o, 8 + 2 * n + max(n * n, 3 * n, 8))


@numba.njit(inline="always")
def packed_at(address, ws_size, n, base_rows, rows):
    """The packed result's view of all_at's buffers (after the summary; layout.all_packed_size)."""
    o = address + 8 * (ws_size + CLOSED_FORM_MAX_ANSWERS * (3 * n + 1) + (base_rows + rows) * (n + 8)
                       + 8 + 2 * n + max(n * n, 3 * n, 8))  # the summary's size: layout.all_summary_size
    return floats_at(o, rows * (n + 8) + ALL_TARGET_ROOM)


@numba.njit(inline="always")
def finish_at(dest, q_out, meta, summary, count, target, packed):
    """all_at's (and all_free_at's) last step and return value. Unless count is negative (q0
    refused) or more than q_out's rows (the caller retries with room), the k = count answers are
    packed as the result keeps them (one copy for Python to take): q_out[:k] row by row, then
    meta[:k], then the target's entries (at most layout.ALL_TARGET_ROOM); the first of them are
    copied into dest (k, n) too (all_solver.into's array; a dest of another width, the empty (0, n)
    default, gets nothing). Returns count with the summary's flags and the number of candidates
    in the bits above it (layout.ALL_COUNT_BITS ...); a negative count as it is."""
    if count < 0:
        return count
    n = q_out.shape[1]
    if dest.shape[1] == n:
        for k in range(min(count, dest.shape[0], q_out.shape[0])):
            for i in range(n):
                dest[k, i] = q_out[k, i]
    if count <= q_out.shape[0]:
        o = 0
        for k in range(count):
            for i in range(n):
                packed[o] = q_out[k, i]
                o += 1
        for k in range(count):
            for j in range(8):
                packed[o] = meta[k, j]
                o += 1
        flat = target.reshape(target.size)
        for i in range(min(flat.size, ALL_TARGET_ROOM)):
            packed[o + i] = flat[i]
    code = count
    if summary[0] == 1.0:
        code |= ALL_COMPLETE
    if summary[1] == 1.0:
        code |= ALL_SINGULAR
    if summary[5] == 1.0:
        code |= ALL_CLOSED_FORM
    return code | (int(summary[2]) << ALL_CANDIDATES_SHIFT)


@numba.njit(inline="always")
def q0_within(q0, n, lower, upper, continuous):
    """q0 finite and within the limits to 1e-12 (continuous joints: finite), as the facade's start
    check (inputs.start_array)."""
    for i in range(n):
        if not math.isfinite(q0[i]) or (not continuous[i] and (q0[i] < lower[i] - 1e-12 or q0[i] > upper[i] + 1e-12)):
            return False
    return True

