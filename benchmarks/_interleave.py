"""The two timing protocols of benchmarks/PROTOCOL.md: tight (calls back to back) and interleaved
(each timed call preceded by a fixed piece of unrelated work, as control code calls a solver
between sensor reads, a control law and other libraries).

Not a benchmark itself: ik.py and kinematics.py time every row with `time_both`.
"""
from __future__ import annotations

import time

import _common  # noqa: F401  (before numpy: pins BLAS threads to 1)
import numpy as np

BLOCK = 25  # problems per block; the two protocols alternate by block (see time_both)
MATRIX_SHAPE = (192, 200)  # float64: 300 KB read by one matrix-vector product
BUFFER_BYTES = 512 * 1024  # written once per 64-byte cache line
HUMANOID_CONFIGS = 16  # pinocchio's sample humanoid cycles through this many configurations


class Interleave:
    """The unrelated work done before every interleaved call (never inside the timed interval):

    1. when pinocchio imports: `forwardKinematics` + `updateFramePlacements` of pinocchio's
       built-in sample humanoid (`buildSampleModelHumanoid()`: a free flyer and 28 joints, 70 frames), another
       robot than the one measured, at one of 16 fixed configurations in turn;
    2. always: `numpy.dot(A, x, out=y)` with A a 192 x 200 float64 matrix (300 KB), and one
       write per 64-byte cache line of a 512 KB buffer (`buf[::8] += 1.0`).

    Together they run some Python, a C++ library and numpy, and stream ~800 KB through the
    caches (more than a per-core L2 of 512 KB), so the measured call finds the caches and
    branch predictors in the state a caller's other work leaves them."""

    def __init__(self, seed=0):
        rng = np.random.default_rng(seed)
        self.A = rng.standard_normal(MATRIX_SHAPE)
        self.x = rng.standard_normal(MATRIX_SHAPE[1])
        self.y = np.empty(MATRIX_SHAPE[0])
        self.buf = np.zeros(BUFFER_BYTES // 8)
        self.pin = None
        try:
            import pinocchio as pin
        except Exception:  # noqa: BLE001 - any import failure: the numpy part alone
            pin = None
        if pin is not None:
            self.pin = pin
            self.model = pin.buildSampleModelHumanoid()
            self.data = self.model.createData()
            q_neutral = pin.neutral(self.model)
            self.configs = [pin.integrate(self.model, q_neutral, 0.5 * rng.standard_normal(self.model.nv))
                            for _ in range(HUMANOID_CONFIGS)]
        self.description = (
            ("pinocchio forwardKinematics + updateFramePlacements of its sample humanoid "
             f"({self.model.njoints - 1} joints, {self.model.nframes} frames), then " if self.pin else
             "(pinocchio not importable: no humanoid FK) ")
            + f"numpy.dot of a {MATRIX_SHAPE[0]}x{MATRIX_SHAPE[1]} float64 matrix "
              f"({self.A.nbytes // 1024} KB) with a vector, and one write per cache line of a "
              f"{BUFFER_BYTES // 1024} KB buffer")

    def __call__(self, k):
        if self.pin is not None:
            self.pin.forwardKinematics(self.model, self.data, self.configs[k % HUMANOID_CONFIGS])
            self.pin.updateFramePlacements(self.model, self.data)
        np.dot(self.A, self.x, out=self.y)
        self.buf[::8] += 1.0


def time_both(prep, call, post, n, interleave, block=BLOCK):
    """Time call(*prep(k)) for k < n in both protocols -> {"tight": (times, outs), "interleaved": ...}.

    prep(k) -> args (untimed); call(*args) is the one timed call; post(raw) -> out (untimed, right
    after the call, before anything else runs). The problems go in blocks of `block`; each block
    is timed in both protocols, tight first in even blocks and interleaved first in odd ones, so
    drift of a shared machine and the memory of the block just solved fall on both alike."""
    clock = time.perf_counter
    res = {mode: ([0.0] * n, [None] * n) for mode in ("tight", "interleaved")}
    for b, start in enumerate(range(0, n, block)):
        ks = range(start, min(n, start + block))
        for mode in (("tight", "interleaved") if b % 2 == 0 else ("interleaved", "tight")):
            times, outs = res[mode]
            work = interleave if mode == "interleaved" else None
            for k in ks:
                args = prep(k)
                if work is not None:
                    work(k)
                t0 = clock()
                raw = call(*args)
                t1 = clock()
                outs[k] = post(raw)
                times[k] = t1 - t0
    return res


def clock_overhead(n, interleave):
    """Medians (tight, interleaved) of a timed call of a Python function that returns at once:
    the floor under every row (the clock and one Python call)."""
    res = time_both(lambda k: (), lambda: None, lambda raw: raw, n, interleave)
    return float(np.median(res["tight"][0])), float(np.median(res["interleaved"][0]))
