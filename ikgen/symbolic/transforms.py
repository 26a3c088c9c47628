"""Exact 4x4 homogeneous transforms (sympy). cos(pi/2) is 0 here, not 6e-17."""
from __future__ import annotations

import sympy as sp


def rot_x(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_y(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def rot_z(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans(x, y, z):
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def xyz_rpy(xyz, rpy):
    """URDF origin: translate, then R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return trans(*xyz) * rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0])


def dh(convention, a, alpha, d, theta):
    if convention == "standard":
        return rot_z(theta) * trans(0, 0, d) * trans(a, 0, 0) * rot_x(alpha)
    return rot_x(alpha) * trans(a, 0, 0) * rot_z(theta) * trans(0, 0, d)


def axis_motion(axis, value, prismatic):
    """Rotation by ``value`` about the unit ``axis`` (Rodrigues), or translation along it."""
    ux, uy, uz = axis
    if prismatic:
        return trans(ux * value, uy * value, uz * value)
    if (ux, uy, uz) == (1, 0, 0):
        return rot_x(value)
    if (ux, uy, uz) == (0, 1, 0):
        return rot_y(value)
    if (ux, uy, uz) == (0, 0, 1):
        return rot_z(value)
    c, s = sp.cos(value), sp.sin(value)
    v = 1 - c
    return sp.Matrix([
        [c + ux * ux * v, ux * uy * v - uz * s, ux * uz * v + uy * s, 0],
        [uy * ux * v + uz * s, c + uy * uy * v, uy * uz * v - ux * s, 0],
        [uz * ux * v - uy * s, uz * uy * v + ux * s, c + uz * uz * v, 0],
        [0, 0, 0, 1]])
