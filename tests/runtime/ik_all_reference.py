"""Independent references for ik_all's tests: numpy DH forward kinematics and the textbook
analytic IK of the UR arms (Hawkins, "Analytic Inverse Kinematics for the Universal Robots
UR-5/UR-10 Arms", 2013), written from the DH table, sharing no code with ikgen."""
from __future__ import annotations

import math

import numpy as np

UR5_DH = {"d1": 0.089159, "a2": -0.425, "a3": -0.39225, "d4": 0.10915, "d5": 0.09465, "d6": 0.0823}
UR5_ALPHA = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
PANDA_ROWS = ((0.0, 0.0, 0.333), (0.0, -math.pi / 2, 0.0), (0.0, math.pi / 2, 0.316), (0.0825, math.pi / 2, 0.0),
              (-0.0825, -math.pi / 2, 0.384), (0.0, math.pi / 2, 0.0), (0.088, math.pi / 2, 0.0))
PANDA_TOOL_D = 0.107


def _standard(a, alpha, d, theta):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]])


def _modified(a, alpha, d, theta):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -d * sa], [st * sa, ct * sa, ca, d * ca], [0, 0, 0, 1.0]])


def ur5_fk(q) -> np.ndarray:
    """T_base_tool of the UR5 (standard DH product)."""
    p = UR5_DH
    a = (0.0, p["a2"], p["a3"], 0.0, 0.0, 0.0)
    d = (p["d1"], 0.0, 0.0, p["d4"], p["d5"], p["d6"])
    T = np.eye(4)
    for i in range(6):
        T = T @ _standard(a[i], UR5_ALPHA[i], d[i], q[i])
    return T


def panda_fk(q) -> np.ndarray:
    """T_base_tool of the Panda (modified DH product, then the flange offset)."""
    T = np.eye(4)
    for (a, alpha, d), qi in zip(PANDA_ROWS, q):
        T = T @ _modified(a, alpha, d, qi)
    tool = np.eye(4)
    tool[2, 3] = PANDA_TOOL_D
    return T @ tool


def pose_error(T, target) -> float:
    """max(position error norm, rotation angle) between two poses."""
    R = T[:3, :3].T @ target[:3, :3]
    skew = 0.5 * math.sqrt((R[2, 1] - R[1, 2]) ** 2 + (R[0, 2] - R[2, 0]) ** 2 + (R[1, 0] - R[0, 1]) ** 2)
    angle = math.atan2(skew, 0.5 * (np.trace(R) - 1.0))  # well conditioned near 0 (acos is not)
    return max(float(np.linalg.norm(T[:3, 3] - target[:3, 3])), angle)


def ur5_analytic(T) -> list:
    """Hawkins' closed form of the UR5: up to 8 answers in (-pi, pi], as many as the target
    has (fewer out of reach). Each answer is returned only when its own FK meets T to 1e-9."""
    p = UR5_DH
    d1, a2, a3, d4, d5, d6 = p["d1"], p["a2"], p["a3"], p["d4"], p["d5"], p["d6"]
    p05 = T @ np.array([0.0, 0.0, -d6, 1.0])
    r = math.hypot(p05[0], p05[1])
    if r < abs(d4):
        return []
    phi = math.atan2(p05[1], p05[0])
    out = []
    for s1 in (1, -1):
        t1 = phi + s1 * math.acos(d4 / r) + math.pi / 2
        c1, n1 = math.cos(t1), math.sin(t1)
        c5 = (T[0, 3] * n1 - T[1, 3] * c1 - d4) / d6
        if abs(c5) > 1.0 + 1e-12:
            continue
        for s5 in (1, -1):
            t5 = s5 * math.acos(max(-1.0, min(1.0, c5)))
            n5 = math.sin(t5)
            if abs(n5) < 1e-12:
                continue  # wrist singular: a continuum (tested separately)
            t6 = math.atan2((-T[0, 1] * n1 + T[1, 1] * c1) / n5, (T[0, 0] * n1 - T[1, 0] * c1) / n5)
            T01 = _standard(0.0, UR5_ALPHA[0], d1, t1)
            T45 = _standard(0.0, UR5_ALPHA[4], d5, t5)
            T56 = _standard(0.0, UR5_ALPHA[5], d6, t6)
            T14 = np.linalg.inv(T01) @ T @ np.linalg.inv(T45 @ T56)
            p13 = T14 @ np.array([0.0, -d4, 0.0, 1.0]) - np.array([0.0, 0.0, 0.0, 1.0])
            n13 = float(np.linalg.norm(p13[:3]))
            c3 = (n13 ** 2 - a2 ** 2 - a3 ** 2) / (2 * a2 * a3)
            if abs(c3) > 1.0:
                continue
            for s3 in (1, -1):
                t3 = s3 * math.acos(c3)
                t2 = -math.atan2(p13[1], -p13[0]) + math.asin(max(-1.0, min(1.0, a3 * math.sin(t3) / n13)))
                T12 = _standard(a2, 0.0, 0.0, t2)
                T23 = _standard(a3, 0.0, 0.0, t3)
                T34 = np.linalg.inv(T12 @ T23) @ T14
                t4 = math.atan2(T34[1, 0], T34[0, 0])
                q = (np.array([t1, t2, t3, t4, t5, t6]) + math.pi) % (2 * math.pi) - math.pi
                if pose_error(ur5_fk(q), T) < 1e-9:
                    out.append(q)
    distinct = []
    for q in out:
        if all(np.abs((q - o + math.pi) % (2 * math.pi) - math.pi).max() > 1e-6 for o in distinct):
            distinct.append(q)
    return distinct


# iiwa14 (robots/iiwa14.yaml): standard DH rows (a, alpha, d), all theta offsets 0
IIWA_ROWS = ((0.0, -math.pi / 2, 0.36), (0.0, math.pi / 2, 0.0), (0.0, math.pi / 2, 0.42), (0.0, -math.pi / 2, 0.0),
             (0.0, -math.pi / 2, 0.4), (0.0, math.pi / 2, 0.0), (0.0, 0.0, 0.126))


def iiwa_fk(q) -> np.ndarray:
    """T_base_tool of the iiwa 14 (standard DH product)."""
    T = np.eye(4)
    for (a, alpha, d), qi in zip(IIWA_ROWS, q):
        T = T @ _standard(a, alpha, d, qi)
    return T
