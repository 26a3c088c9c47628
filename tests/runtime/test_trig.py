"""runtime/trig.sin_cos, the kernels' sine and cosine: judged against numpy's (libm's) values."""
from __future__ import annotations

import math

import numba
import numpy as np

from ikgen.runtime.trig import sin_cos


@numba.njit(cache=True)
def _both(x, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = sin_cos(x[i])


def test_within_one_ulp_of_libm_and_its_special_values():
    rng = np.random.default_rng(2)
    quarter = np.arange(-400, 401) * (math.pi / 4)  # the reduction's boundaries, and either side
    x = np.concatenate([rng.uniform(-7.0, 7.0, 100_000), rng.uniform(-1e5, 1e5, 100_000), quarter,
                        np.nextafter(quarter, np.inf), np.nextafter(quarter, -np.inf), [0.0, -0.0, 1e-300, 1e5],
                        rng.uniform(-1e12, 1e12, 1000), [1e300, -1e300, math.inf, -math.inf, math.nan]])
    out = np.empty((2, x.size))
    _both(x, out)
    with np.errstate(invalid="ignore"):
        expected = np.sin(x), np.cos(x)
    for got, want in zip(out, expected):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        ok = ~np.isnan(want)
        assert np.abs(got[ok] - want[ok]).max() <= 2.3e-16  # absolute
        big = ok & (np.abs(want) >= 1e-3)
        assert (np.abs(got[big] - want[big]) <= np.spacing(np.abs(want[big]))).all()  # and 1 ulp
