"""KinematicModel: exact forward kinematics and Jacobian of a RobotSpec.

For a chain (DH or URDF) the task is the tool pose ``T_base_tool`` (4x4) and the Jacobian is
the 6xn geometric Jacobian in the base frame: rows 0-2 the linear velocity of the tool
origin, rows 3-5 the angular velocity, both expressed in the base frame. For the FK
expression form the task is the vector ``mu(q)`` and the Jacobian is d(mu)/dq, the
lecture's board of partial derivatives.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ikgen.description.spec import AxisLink, DHLink, RobotSpec, Transform
from ikgen.symbolic import transforms as tf
from ikgen.symbolic.checks import MAX_EXPANDED_TERMS, MAX_EXPANDED_TERMS_TOTAL, check_finite, expanded_terms
from ikgen.symbolic.expr import to_sympy


@dataclass
class KinematicModel:
    spec: RobotSpec
    q: tuple                 # joint symbols q0..q{n-1}
    task_values: list        # vector task: mu entries; pose: the 12 entries of T (R row-major, then p)
    jacobian: sp.Matrix      # (m, n)
    points: list             # list of point tuples (k points of dimension 2 or 3) for drawing


def turn_periodic(model: KinematicModel) -> tuple:
    """(n,) bool: does the task value repeat when joint i turns by 2 pi? Chains: every revolute
    joint (it enters only through the sine and cosine of a rotation). FK expressions: when sympy's
    own evaluation proves mu(q + 2 pi e_i) - mu(q) = 0 (cos(q + 2 pi) -> cos(q)); an expression it
    cannot prove periodic (q * sin(q), cos(q / 2)) counts as not, which only means that the loop
    clamps that joint at its limits instead of moving it a turn back inside. A difference whose
    expansion would exceed MAX_EXPANDED_TERMS terms, or the budget of the whole robot, is not
    expanded (it counts as not proven), so that (a + b)**48 or 64 x 64 entries cost no minutes."""
    spec = model.spec
    if spec.form != "fk":
        return tuple(j.type == "revolute" for j in spec.joints)
    budget = [MAX_EXPANDED_TERMS_TOTAL]
    return tuple(j.type == "revolute" and all(_turns_back(f, model.q[i], budget) for f in model.task_values)
                 for i, j in enumerate(spec.joints))


def _turns_back(f, q, budget):
    """True when f(q + 2 pi) - f(q) expands to 0 (within the bounds; ``budget``: terms left)."""
    if q not in f.free_symbols:
        return True
    difference = f.subs({q: q + 2 * sp.pi}) - f
    if difference == 0:
        return True
    terms = expanded_terms(difference)
    if terms > MAX_EXPANDED_TERMS or terms > budget[0]:
        return False
    budget[0] -= terms
    return sp.expand(difference) == 0


def joint_symbols(n):
    return tuple(sp.Symbol(f"q{i}", real=True) for i in range(n))


def build_model(spec: RobotSpec) -> KinematicModel:
    q = joint_symbols(spec.dof)
    params = {name: sp.Float(value) if value != int(value) else sp.Integer(int(value))
              for name, value in spec.parameters}
    model = _fk_model(spec, q, params) if spec.form == "fk" else _chain_model(spec, q, params)
    check_finite(model)
    return model


def _fk_model(spec, q, params):
    symbols = dict(params)
    symbols.update({j.name: q[i] for i, j in enumerate(spec.joints)})
    mu = [to_sympy(text, symbols) for _, text in spec.fk]
    # d mu_r / d q_c is 0 where q_c does not occur: skipping those diffs gives the same matrix
    free = [f.free_symbols for f in mu]
    J = sp.Matrix(len(mu), len(q), lambda r, c: mu[r].diff(q[c]) if q[c] in free[r] else sp.S.Zero)
    points = [tuple(to_sympy(t, symbols) for t in coords) for _, coords in spec.points]
    return KinematicModel(spec, q, mu, J, points)


def _transform_matrix(transform: Transform | None, symbols, float_angles=False):
    """``float_angles``: a float angle becomes a sympy Float, so its sine and cosine are numbers.
    URDF origins use it: an exact rational angle leaves cos(c) as an atom that never combines,
    and a chain of general origins then grows without bound.
    Exact angles (ints, expressions such as 'pi/2') stay exact either way."""
    if transform is None:
        return sp.eye(4)
    xyz = [to_sympy(v, symbols) for v in transform.xyz]
    rpy = [sp.Float(v) if float_angles and isinstance(v, float) else to_sympy(v, symbols) for v in transform.rpy]
    return tf.xyz_rpy(xyz, rpy)


def chain_frames(spec: RobotSpec, q, params):
    """Walk the chain: returns (T_base_tool, [(T_base_joint_i, axis_i, prismatic_i)], origins).

    ``T_base_joint_i`` is the frame the joint moves in (before its own motion); ``axis_i`` its
    unit axis in that frame; ``origins`` the positions of every joint frame and the tool."""
    symbols = dict(params)
    T = _transform_matrix(spec.base, symbols)
    joints, origins = [], [tuple(T[:3, 3])]
    for link in spec.chain:
        if isinstance(link, DHLink):
            joint = spec.joints[link.joint]
            a, alpha, d, theta = (to_sympy(getattr(link, k), symbols) for k in ("a", "alpha", "d", "theta"))
            prismatic = joint.type == "prismatic"
            if link.convention == "standard":
                # the joint moves about/along z of the previous frame
                joints.append((T, (0, 0, 1), prismatic))
                T = T * tf.dh("standard", a, alpha, d + (q[link.joint] if prismatic else 0),
                              theta + (0 if prismatic else q[link.joint]))
            else:
                T = T * tf.rot_x(alpha) * tf.trans(a, 0, 0)
                joints.append((T, (0, 0, 1), prismatic))
                T = T * tf.rot_z(theta + (0 if prismatic else q[link.joint])) * \
                    tf.trans(0, 0, d + (q[link.joint] if prismatic else 0))
        elif isinstance(link, AxisLink):
            T = T * _transform_matrix(link.origin, symbols, float_angles=True)
            if link.joint is not None:
                joint = spec.joints[link.joint]
                prismatic = joint.type == "prismatic"
                axis = tuple(sp.nsimplify(a) if float(a).is_integer() else sp.Float(a) for a in link.axis)
                joints.append((T, axis, prismatic))
                T = T * tf.axis_motion(axis, q[link.joint], prismatic)
        else:  # pragma: no cover - spec construction guarantees the kinds
            raise TypeError(type(link))
        origins.append(tuple(T[:3, 3]))
    T = T * _transform_matrix(spec.tool, symbols)
    origins.append(tuple(T[:3, 3]))
    return T, joints, _dedupe_points(origins)


def _dedupe_points(points):
    out = []
    for p in points:
        if not out or tuple(p) != tuple(out[-1]):  # structural: drops the obvious repeats only
            out.append(p)
    return out


def _chain_model(spec, q, params):
    T, joints, origins = chain_frames(spec, q, params)
    p = T[:3, 3]
    n = spec.dof
    J = sp.zeros(6, n)
    order = [link.joint for link in spec.chain if getattr(link, "joint", None) is not None]
    for (T_j, axis, prismatic), i in zip(joints, order):
        z = T_j[:3, :3] * sp.Matrix(axis)
        if prismatic:
            J[:3, i] = z
        else:
            J[:3, i] = z.cross(p - T_j[:3, 3])
            J[3:, i] = z
    if spec.task == "position":
        return KinematicModel(spec, q, list(p), J[:3, :], origins)
    values = [T[r, c] for r in range(3) for c in range(3)] + list(p)
    return KinematicModel(spec, q, values, J, origins)
