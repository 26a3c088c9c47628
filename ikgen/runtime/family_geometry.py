"""The float arrays the closed-form families' jitted solvers read their geometry from (numpy only:
the build packs an arm's geometry into its generated module, and the run time can pack a chain it
derives itself, e.g. a 7-joint arm's 6 joints at a value of the locked one).

A chain is given in product-of-exponentials form, all in the base frame at q = 0: axes (6, 3)
unit h_i, points (6, 3) o_i on each axis, M (4, 4) the tool pose T_base_tool(0); for a prismatic
joint, h_i is its direction and o_i any point. ``pack_geometry(kind, axes, points, M)`` assumes the
chain is of that family (``ikgen.analysis.families`` decides that) and returns its layout, named
in each ``_pack_<kind>`` below and in the solver module's docstring.

A "mirrored" kind is the family solved on the chain read from the tool back to the base:
T(q)^-1 = e6'(q6) ... e1'(q1) M^-1 with axes -R_M^T h_i and points M^-1 o_i in the tool frame, in
order 6..1 (``mirror_chain``). Its layout is the base family's on the mirrored chain.
"""
from __future__ import annotations

import numpy as np

from ikgen.runtime.layout import SPHERICAL_SIZE, THREE_PARALLEL_SIZE
from ikgen.runtime.search_geometry import PACKERS as SEARCH_PACKERS

# The tolerances of the family tests (analysis/families.py at build time, runtime/free_joint.py
# on a locked chain at run time): axes are parallel when |h_i x h_j| < PARALLEL_TOL, lines meet
# when their distance is below MEET_TOL times the reach, and "general" axes are at least
# GENERIC_TOL away from the special case
PARALLEL_TOL = 1e-9
MEET_TOL = 1e-9
GENERIC_TOL = 1e-6


def meeting_point(o1, h1, o2, h2) -> np.ndarray:
    """The point midway between the nearest points of two non-parallel lines (where they meet)."""
    s, t = np.linalg.lstsq(np.column_stack([h1, -h2]), o2 - o1, rcond=None)[0]
    return 0.5 * ((o1 + s * h1) + (o2 + t * h2))


def unit_normal(h) -> np.ndarray:
    """A unit vector normal to h (deterministic: from the base axis least aligned with h)."""
    e = np.zeros(3)
    e[int(np.argmin(np.abs(h)))] = 1.0
    x = np.cross(h, e)
    return x / np.linalg.norm(x)


def mirror_chain(axes, points, M):
    """The chain read from the tool to the base (see the module docstring): (axes, points, M^-1),
    joints in order 6..1, joint values unchanged."""
    axes, points, M = (np.asarray(a, dtype=float) for a in (axes, points, M))
    R, p = M[:3, :3], M[:3, 3]
    Minv = np.eye(4)
    Minv[:3, :3] = R.T
    Minv[:3, 3] = -R.T @ p
    axes_m = -(axes @ R)[::-1]  # row i: -R^T h_i
    points_m = ((points - p) @ R)[::-1]  # row i: R^T (o_i - p)
    return axes_m, points_m, Minv


def _pack_three_parallel(axes, points, M):
    """h1, h, h5, h6, x (a unit vector normal to h), o1, o2, c, u = p_M - c, R_M (row-major, 9),
    a = o3 - o2, b = o4 - o3, c4 = c - o4, d1 = h . (c - o1), signs s2, s3, s4 of h2, h3, h4 along h;
    h = h2, c where axes 5 and 6 meet."""
    h1, h, h3, h4, h5, h6 = axes
    o1, o2, o3, o4, o5, o6 = points
    c = meeting_point(o5, h5, o6, h6)
    signs = [float(np.sign(np.dot(k, h))) for k in (h, h3, h4)]
    g = [*h1, *h, *h5, *h6, *unit_normal(h), *o1, *o2, *c, *(M[:3, 3] - c), *M[:3, :3].ravel(),
         *(o3 - o2), *(o4 - o3), *(c - o4), float(np.dot(h, c - o1)), *signs]
    assert len(g) == THREE_PARALLEL_SIZE
    return g


def _pack_spherical(axes, points, M):
    """h1, ..., h6, o1, o2, o3, c, u = p_M - c, R_M (row-major, 9), x4 (a unit vector normal to
    h4), p12; c where axes 4-6 meet (from axes 4 and 5), p12 where axes 1 and 2 meet (zeros when
    they are parallel)."""
    c = meeting_point(points[3], axes[3], points[4], axes[4])
    if np.linalg.norm(np.cross(axes[0], axes[1])) > 1e-6:
        p12 = meeting_point(points[0], axes[0], points[1], axes[1])
    else:
        p12 = np.zeros(3)
    g = [*axes.ravel(), *points[:3].ravel(), *c, *(M[:3, 3] - c), *M[:3, :3].ravel(), *unit_normal(axes[3]), *p12]
    assert len(g) == SPHERICAL_SIZE
    return g


_PACKERS = {
    "three_parallel": _pack_three_parallel,
    "spherical_two_parallel": _pack_spherical,
    "spherical_two_intersecting": _pack_spherical,
    "spherical_two_intersecting_prismatic": _pack_spherical,
    "spherical": _pack_spherical,
}


def family_kinds() -> tuple[str, ...]:
    """Every kind pack_geometry knows: the exact families and their mirrored forms, then the
    search families (``search_geometry``)."""
    return tuple(sorted(_PACKERS)) + tuple(f"{k}_mirrored" for k in sorted(_PACKERS)) + tuple(SEARCH_PACKERS)


def pack_geometry(kind: str, axes, points, M) -> np.ndarray:
    """The geometry array (float64) of the family ``kind`` for the chain (axes (6, 3), points
    (6, 3), M (4, 4); see the module docstring). ``kind`` ending in ``_mirrored``: the base family
    on mirror_chain(axes, points, M)."""
    axes, points, M = (np.asarray(a, dtype=float) for a in (axes, points, M))
    if axes.shape != (6, 3) or points.shape != (6, 3) or M.shape != (4, 4):
        raise ValueError(f"pack_geometry: axes and points must be (6, 3) and M (4, 4), got {axes.shape}, "
                         f"{points.shape}, {M.shape}")
    if kind in SEARCH_PACKERS:
        return np.asarray(SEARCH_PACKERS[kind](axes, points, M), dtype=float)
    base = kind[:-len("_mirrored")] if kind.endswith("_mirrored") else kind
    if base not in _PACKERS:
        raise ValueError(f"pack_geometry: unknown family {kind!r}; expected one of {', '.join(family_kinds())}")
    if base != kind:
        axes, points, M = mirror_chain(axes, points, M)
    return np.array(_PACKERS[base](axes, points, M), dtype=float)
