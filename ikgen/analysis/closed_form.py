"""Which arms have a closed-form IK, and the geometry their generated module needs for it.

Read off the planned kernels numerically at build time (no sympy work): at q = 0 the geometric
Jacobian's columns give each joint's axis h_i (angular part; a prismatic joint's direction is
the linear part) and a point o_i on it (o_i = p_tool + h_i x v_i), and FK gives T(0). That
product-of-exponentials form is checked against FK at a few configurations before it is trusted;
the chain is then classified (``families.classify``) and its family's geometry packed
(``runtime.family_geometry.pack_geometry``). An arm that fails any test simply has no closed
form, and the numeric loop is unchanged for it.

Only the start depends on this geometry: the loop still confirms every answer by its own FK,
so geometry that is off by the tolerances in ``families`` costs an iteration, never a wrong answer.
"""
from __future__ import annotations

import numpy as np

from ikgen.analysis.families import POE_TOL, classify, meet
from ikgen.codegen.kernel_source import python_function
from ikgen.runtime.family_geometry import MEET_TOL, meeting_point, pack_geometry
from ikgen.runtime.rotations import axis_angle_matrix

_CHECK_Q = ((0.3, -0.7, 1.1, -1.9, 2.3, -2.9, 0.5), (-2.2, 1.4, -0.4, 0.9, -1.3, 2.6, -0.8),
            (1.7, 2.8, -2.5, -0.2, 0.6, 1.9, 2.2))


def poe_fk(axes, points, types, M, q):
    """T(q) = e1(q1) ... e6(q6) M: numpy, the independent FK the product-of-exponentials form gives."""
    T = np.eye(4)
    for h, o, kind, t in zip(axes, points, types, q, strict=True):
        E = np.eye(4)
        if kind == "prismatic":
            E[:3, 3] = t * np.asarray(h)
        else:
            E[:3, :3] = axis_angle_matrix(h, t)
            E[:3, 3] = o - E[:3, :3] @ o
        T = T @ E
    return T @ M


def chain_at_zero(spec, kernels):
    """(axes (n, 3), points (n, 3), M (4, 4), reach) read off the kernels at q = 0 and checked
    against FK, or None when the kernels are not a product of exponentials in joint order."""
    order = [link.joint for link in spec.chain if getattr(link, "joint", None) is not None]
    if order != list(range(spec.dof)):
        return None
    by_name = {k.name: k for k in kernels}
    fkj = python_function(by_name["fk_jacobian"])
    fk = python_function(by_name["fk"])
    n = spec.dof
    M, J = np.zeros((4, 4)), np.zeros((6, n))
    try:
        fkj(np.zeros(n), M, J)
    except (ArithmeticError, ValueError):
        return None
    types = [j.type for j in spec.joints]
    axes, points = np.zeros((n, 3)), np.zeros((n, 3))
    for i, kind in enumerate(types):
        if kind == "prismatic":
            norm = np.linalg.norm(J[:3, i])
            if norm < 1e-12:
                return None
            axes[i], points[i] = J[:3, i] / norm, M[:3, 3]
        else:
            norm = np.linalg.norm(J[3:, i])
            if norm < 1e-12:
                return None
            axes[i] = J[3:, i] / norm
            points[i] = M[:3, 3] + np.cross(axes[i], J[:3, i])
    reach = max(1.0, float(np.linalg.norm(M[:3, 3])), *(float(np.linalg.norm(o)) for o in points))
    out = np.zeros((4, 4))
    for q in _CHECK_Q:
        try:
            fk(np.array(q[:n]), out)
        except (ArithmeticError, ValueError):
            return None
        if not np.all(np.abs(out - poe_fk(axes, points, types, M, q[:n])) <= POE_TOL * reach):
            return None
    return axes, points, M, reach


def clean_floats(values, digits=12):
    """Rounded (the generated text must not depend on a libm's last bits); no -0.0."""
    return [round(float(v), digits) + 0.0 for v in values]


def closed_form(spec, kernels):
    """(kind, geometry): the family (``families.classify``) with its float list
    (``family_geometry.pack_geometry``'s layout), or (None, []) for an arm without a closed form."""
    if spec.task != "pose" or spec.dof != 6:
        return None, []
    chain = chain_at_zero(spec, kernels)
    if chain is None:
        return None, []
    axes, points, M, reach = chain
    kind = classify(axes, points, [j.type for j in spec.joints], reach)
    if kind is None:
        return None, []
    return kind, clean_floats(pack_geometry(kind, axes, points, M))


def _meeting(axes, points, joints, reach):
    """The point where the revolute axes ``joints`` (2 or 3) meet, or None: the first two clearly
    not parallel and meeting, the third (if any) through their meeting point (families.meet's
    tolerance)."""
    i, j = joints[0], joints[1]
    if not meet(points[i], axes[i], points[j], axes[j], reach):
        return None
    c = meeting_point(points[i], axes[i], points[j], axes[j])
    for k in joints[2:]:
        if float(np.linalg.norm(np.cross(c - points[k], axes[k]))) > MEET_TOL * reach:
            return None
    return c


def jacobian_wrist(spec, kernels):
    """[first, count, tool, cx, cy, cz]: the axes first .. first + count - 1 of a 6-joint pose arm
    meet in one point c (count 3: a spherical wrist, or a spherical joint at the base; count 2: two
    axes), at the tool end (tool 1.0, c in the tool frame) or at the base (0.0, c in the base
    frame); ik_all's singularity test takes det J from them (all_solutions_core.wrist_det).
    Zeros when no such axes (count 0). Any arm, with or without a closed form."""
    none = [0.0] * 6
    if spec.task != "pose" or spec.dof != 6:
        return none
    chain = chain_at_zero(spec, kernels)
    if chain is None:
        return none
    axes, points, M, reach = chain
    revolute = [j.type == "revolute" for j in spec.joints]
    for joints, tool in (((3, 4, 5), True), ((0, 1, 2), False), ((4, 5), True), ((0, 1), False)):
        if not all(revolute[k] for k in joints):
            continue
        c = _meeting(axes, points, joints, reach)
        if c is None:
            continue
        if tool:  # fixed in the tool frame: c_tool = M^-1 c
            c = M[:3, :3].T @ (c - M[:3, 3])
        return clean_floats([joints[0], len(joints), 1.0 if tool else 0.0, *c])
    return none
