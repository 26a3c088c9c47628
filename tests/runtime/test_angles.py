"""The angle wrap and the splitmix64 stream: the jitted and the plain forms agree, and the stream
is splitmix64 (the start tables and the restarts' draws depend on its exact values)."""
from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from ikgen.runtime.angles import UNIT_53, TWO_PI, splitmix64_bits, wrap_angles
from ikgen.runtime.joint_space import rand, rng_state, wrap_angle

_MASK = (1 << 64) - 1


def _reference(state, count):
    """splitmix64 written out with its published constants."""
    out = []
    for _ in range(count):
        state = (state + 0x9E3779B97F4A7C15) & _MASK
        z = ((state ^ (state >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        out.append((z ^ (z >> 31)) >> 11)
    return out


def test_the_plain_stream_is_splitmix64():
    stream = splitmix64_bits(0)
    assert [next(stream) for _ in range(100)] == _reference(0, 100)


@numba.njit
def _draws(seed, count):
    """The first state and draws of a solve's restarts, as the loop makes them (uint64 state)."""
    state = rng_state(seed)
    first = state
    out = np.empty(count)
    for i in range(count):
        out[i], state = rand(state)
    return first, out


@pytest.mark.parametrize("seed", [0, 1, -5, 2**62, -2**63])
def test_the_jitted_draws_are_the_plain_stream_times_2_to_the_minus_53(seed):
    first, draws = _draws(seed, 50)
    assert int(first) == (seed * 0x2545F4914F6CDD1D + 1) & _MASK
    assert draws.tolist() == [bits * UNIT_53 for bits in _reference(int(first), 50)]
    assert np.all((draws >= 0.0) & (draws < 1.0))


def test_wrap_angle_and_wrap_angles_agree_and_land_in_minus_pi_to_pi():
    x = np.concatenate([np.linspace(-40.0, 40.0, 2001), [math.pi, -math.pi, TWO_PI, 0.0, 1e6]])
    wrapped = wrap_angles(x)
    jitted = np.array([wrap_angle(v) for v in x])
    assert np.all(wrapped >= -math.pi) and np.all(wrapped < math.pi)
    assert np.all(jitted >= -math.pi) and np.all(jitted < math.pi)
    assert np.abs(wrapped - jitted).max() < 1e-9
    assert np.abs(np.cos(wrapped) - np.cos(x)).max() < 1e-9 and np.abs(np.sin(wrapped) - np.sin(x)).max() < 1e-9
