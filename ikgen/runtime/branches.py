"""Branch labels of closed-form answers: which root of each two-root subproblem an answer took.

For the UR family (``three_parallel``: axes 2-4 parallel, 5 and 6 meeting; layout of g in
``closed_form``) each answer picks one of two roots at q1 (sp4: the shoulder), q3 (sp3: the
elbow) and q5 (sp4: the wrist). A subproblem h . rot(k, t) p = d has the roots t = phi +- delta
with phi = atan2(B, A) fixed by the geometry and the target; the branch of an answer is the sign
of sin(t - phi), the +- of that formula, as the UR literature names them (shoulder left/right,
elbow up/down, wrist flip; Hawkins 2013). Which physical side + is follows the axis directions
of the robot file. numpy only (made when ``AllSolutions.branches`` is read).

For the spherical-wrist arms with axes 2, 3 parallel (``spherical_two_parallel``: the Puma 560,
KUKA KR; layout of g in ``spherical``) the same three roots: q1 (sp4: the shoulder), q3 (sp3, the
distance |e3(c) - o2| written as h . rot(h3, t) p = d: the elbow) and q5 (sp4: the wrist).
"""
from __future__ import annotations

import numpy as np


def _sp4_phase(h, k, p):
    """phi of h . rot(k, t) p = A cos t + B sin t + const: atan2(B, A)."""
    A = h @ p - (k @ p) * (h @ k)
    B = h @ np.cross(k, p)
    return np.arctan2(B, A)


def three_parallel_branches(g, target, q) -> np.ndarray:
    """(k, 3) int8 signs (+1 / -1) of the shoulder, elbow and wrist roots of answers q (k, 6) of
    target (4, 4), for the geometry g of ``three_parallel``."""
    g = np.asarray(g)
    h1, h, h5, h6 = g[0:3], g[3:6], g[6:9], g[9:12]
    o1, u, R_M = g[15:18], g[24:27], g[27:36].reshape(3, 3)
    a, b, sg3 = g[36:39], g[39:42], g[47]
    R = target[:3, :3] @ R_M.T
    w = target[:3, 3] - R @ u
    phi1 = _sp4_phase(h, -h1, w - o1)
    a_n = a - (h @ a) * h
    b_n = b - (h @ b) * h
    phi3 = _sp4_phase(-a_n, h, b_n)
    phi5 = _sp4_phase(h, h5, h6)
    q = np.asarray(q).reshape(-1, 6)
    signs = np.stack([np.sin(q[:, 0] - phi1), np.sin(sg3 * q[:, 2] - phi3), np.sin(q[:, 4] - phi5)], axis=1)
    return np.where(signs >= 0, 1, -1).astype(np.int8)


def spherical_two_parallel_branches(g, target, q) -> np.ndarray:
    """(k, 3) int8 signs (+1 / -1) of the shoulder, elbow and wrist roots of answers q (k, 6) of
    target (4, 4), for the geometry g of ``spherical_two_parallel``."""
    g = np.asarray(g)
    h1, h2, h3, h4, h5, h6 = (g[i:i + 3] for i in range(0, 18, 3))
    o1, o2, o3, c, u = g[18:21], g[21:24], g[24:27], g[27:30], g[30:33]
    R = target[:3, :3] @ g[33:42].reshape(3, 3).T
    w = target[:3, 3] - R @ u
    phi1 = _sp4_phase(h2, -h1, w - o1)  # h2 . rot(-h1, q1) (w - o1) = h2 . (c - o1)
    # |rot(h3, q3) (c - o3) - (o2 - o3)| = |e1^-1(w) - o2|: -(o2 - o3) . rot(h3, q3) (c - o3) = const
    phi3 = _sp4_phase(o3 - o2, h3, c - o3)
    phi5 = _sp4_phase(h4, h5, h6)  # h4 . rot(h5, q5) h6 = h4 . Rw h6
    q = np.asarray(q).reshape(-1, 6)
    signs = np.stack([np.sin(q[:, 0] - phi1), np.sin(q[:, 2] - phi3), np.sin(q[:, 4] - phi5)], axis=1)
    return np.where(signs >= 0, 1, -1).astype(np.int8)


BRANCH_FUNCTIONS = {"three_parallel": three_parallel_branches,
                    "spherical_two_parallel": spherical_two_parallel_branches}
