"""A 6-joint DH arm (UR5, robots/ur5.yaml): generated FK equals a plain-numpy DH product."""
from __future__ import annotations

import math

import numpy as np

# Universal Robots' published standard DH table for the UR5 (a, alpha, d), joint offsets 0.
UR5_DH = [(0.0, math.pi / 2, 0.089159), (-0.425, 0.0, 0.0), (-0.39225, 0.0, 0.0),
          (0.0, math.pi / 2, 0.10915), (0.0, -math.pi / 2, 0.09465), (0.0, 0.0, 0.0823)]


def dh_standard(a, alpha, d, theta):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0, sa, ca, d],
                     [0, 0, 0, 1]])


def test_ur5_generated_fk_matches_numpy_dh_product(ur5, rng):
    for _ in range(50):
        q = rng.uniform(ur5.lower, ur5.upper)
        T = np.eye(4)
        for (a, alpha, d), theta in zip(UR5_DH, q):
            T = T @ dh_standard(a, alpha, d, theta)
        assert np.allclose(ur5.fk(q), T, atol=1e-13)


def test_ur5_zero_pose_matches_the_published_geometry(ur5):
    # at q = 0 the UR5 lies stretched along -x: x = a2 + a3, y = -(d4 + d6), z = d1 - d5
    T = ur5.fk(np.zeros(6))
    assert np.allclose(T[:3, 3], [-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465], atol=1e-12)
