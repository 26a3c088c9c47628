"""Which arms have a closed-form IK, and the geometry their generated module needs for it.

Read off the planned kernels numerically at build time (no sympy work): at q = 0 the geometric
Jacobian's columns give each joint's axis h_i (angular part) and a point o_i on it
(o_i = p_tool + h_i x v_i), and FK gives T(0). That product-of-exponentials form is checked
against FK at a few configurations before it is trusted; an arm that fails any test simply has
no closed-form start (``ikgen.runtime.closed_form``), and the numeric loop is unchanged for it.

Only the start depends on this geometry: the loop still confirms every answer by its own FK,
so geometry that is off by the tolerances below costs an iteration, never a wrong answer.
"""
from __future__ import annotations

import numpy as np

from ikgen.codegen.kernel_source import python_function
from ikgen.runtime.layout import THREE_PARALLEL_SIZE
from ikgen.runtime.rotations import axis_angle_matrix

PARALLEL_TOL = 1e-9   # |h_i x h_j| below this: parallel axes
MEET_TOL = 1e-9       # m (relative to the reach): axes this close meet
POE_TOL = 1e-9        # the product-of-exponentials form must match FK this closely (relative)
_CHECK_Q = ((0.3, -0.7, 1.1, -1.9, 2.3, -2.9, 0.5), (-2.2, 1.4, -0.4, 0.9, -1.3, 2.6, -0.8),
            (1.7, 2.8, -2.5, -0.2, 0.6, 1.9, 2.2))


def _poe(axes, points, M, q):
    T = np.eye(4)
    for h, o, t in zip(axes, points, q, strict=True):
        E = np.eye(4)
        E[:3, :3] = axis_angle_matrix(h, t)
        E[:3, 3] = o - E[:3, :3] @ o
        T = T @ E
    return T @ M


def _unit_normal(h):
    """A unit vector normal to h (deterministic: from the base axis least aligned with h)."""
    e = np.zeros(3)
    e[int(np.argmin(np.abs(h)))] = 1.0
    x = np.cross(h, e)
    return x / np.linalg.norm(x)


def _clean(values, digits=12):
    """Rounded (the generated text must not depend on a libm's last bits); no -0.0."""
    return [round(float(v), digits) + 0.0 for v in values]


def closed_form(spec, kernels):
    """(kind, geometry): kind "three_parallel" with its float list (runtime.closed_form's layout),
    or (None, []) for an arm without a closed-form start."""
    if spec.task != "pose" or spec.dof != 6 or any(j.type != "revolute" for j in spec.joints):
        return None, []
    order = [link.joint for link in spec.chain if getattr(link, "joint", None) is not None]
    if order != list(range(6)):
        return None, []
    by_name = {k.name: k for k in kernels}
    fkj = python_function(by_name["fk_jacobian"])
    fk = python_function(by_name["fk"])
    M, J = np.zeros((4, 4)), np.zeros((6, 6))
    try:
        fkj(np.zeros(6), M, J)
    except (ArithmeticError, ValueError):
        return None, []
    axes = [J[3:, i] / np.linalg.norm(J[3:, i]) for i in range(6)]
    points = [M[:3, 3] + np.cross(h, J[:3, i]) for i, h in enumerate(axes)]
    reach = max(1.0, float(np.linalg.norm(M[:3, 3])), *(float(np.linalg.norm(o)) for o in points))
    out = np.zeros((4, 4))
    for q in _CHECK_Q:
        fk(np.array(q[:6]), out)
        if not np.all(np.abs(out - _poe(axes, points, M, q[:6])) <= POE_TOL * reach):
            return None, []
    h1, h2, h3, h4, h5, h6 = axes
    h = h2
    parallel = all(np.linalg.norm(np.cross(h, k)) < PARALLEL_TOL for k in (h3, h4))
    if not parallel or any(np.linalg.norm(np.cross(h, k)) < 1e-6 for k in (h1, h5)) or \
            np.linalg.norm(np.cross(h5, h6)) < 1e-6:
        return None, []
    # where axes 5 and 6 meet: the nearest points of the two lines
    o5, o6 = points[4], points[5]
    n = np.cross(h5, h6)
    gap = abs(float(np.dot(o6 - o5, n))) / np.linalg.norm(n)
    if gap > MEET_TOL * reach:
        return None, []
    # o5 + s h5 = o6 + t h6 (least squares: the lines meet within MEET_TOL)
    s, t = np.linalg.lstsq(np.column_stack([h5, -h6]), o6 - o5, rcond=None)[0]
    c = 0.5 * ((o5 + s * h5) + (o6 + t * h6))
    o1, o2, o3, o4 = points[:4]
    signs = [float(np.sign(np.dot(k, h))) for k in (h2, h3, h4)]
    geometry = [*h1, *h, *h5, *h6, *_unit_normal(h), *o1, *o2, *c, *(M[:3, 3] - c), *M[:3, :3].ravel(),
                *(o3 - o2), *(o4 - o3), *(c - o4), float(np.dot(h, c - o1)), *signs]
    assert len(geometry) == THREE_PARALLEL_SIZE
    return "three_parallel", _clean(geometry)
