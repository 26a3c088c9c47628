"""A full turn, the numpy angle wrap and splitmix64: plain Python and numpy, no numba.

The one home of these constants: the jitted loop (``joint_space``), the closed form, the
build-time start table (``ikgen.analysis.start_table``) and the Python facade (which must not
import numba: a robot backed by a compiled twin runs without it) all take them from here.
"""
from __future__ import annotations

import math

import numpy as np

TWO_PI = 2.0 * math.pi  # a full turn (rad)

# splitmix64 (Steele, Lea and Flood 2014): pure 64-bit integer arithmetic, the same stream on
# every platform and numpy version
SPLITMIX64_GAMMA = 0x9E3779B97F4A7C15
SPLITMIX64_MIX1 = 0xBF58476D1CE4E5B9
SPLITMIX64_MIX2 = 0x94D049BB133111EB
SEED_MULTIPLIER = 0x2545F4914F6CDD1D  # a user's seed s starts the loop's stream at s * this + 1
UNIT_53 = 1.0 / 9007199254740992.0    # 2^-53: 53 random bits -> a float in [0, 1)

_MASK = (1 << 64) - 1


def splitmix64_bits(state: int):
    """The stream of 53-bit random integers from ``state`` (an int): the plain-Python form of
    ``joint_space.rand`` (which returns them times UNIT_53)."""
    while True:
        state = (state + SPLITMIX64_GAMMA) & _MASK
        z = state
        z = ((z ^ (z >> 30)) * SPLITMIX64_MIX1) & _MASK
        z = ((z ^ (z >> 27)) * SPLITMIX64_MIX2) & _MASK
        yield (z ^ (z >> 31)) >> 11


def wrap_angles(x):
    """x (array or scalar, rad) wrapped into [-pi, pi), as numpy: (x + pi) mod 2 pi - pi.
    (The jitted ``joint_space.wrap_angle`` computes x - 2 pi floor((x + pi) / 2 pi): the same
    value, which may differ in the last bit.)"""
    return (x + np.pi) % TWO_PI - np.pi
