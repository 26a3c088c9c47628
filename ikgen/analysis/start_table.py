"""The start table of a generated module: configurations spread over the joint limits and
their FK, computed at build time so that a solve can start from the tabled configuration whose
pose is nearest its target (``ikgen.runtime.loop.solve``).

Deterministic by construction: the draws come from splitmix64 with a fixed seed (pure integer
arithmetic, no library RNG whose streams may change between versions), and the printed values
are rounded (q to 1e-4, the FK to 1e-6), far above any last-bit difference of a libm.
"""
from __future__ import annotations

import math

import numpy as np

from ikgen.codegen.kernel_source import python_function
from ikgen.runtime.angles import UNIT_53, splitmix64_bits
from ikgen.runtime.layout import START_TABLE_ROWS

MAX_DRAWS = 8  # draws per row: FK may be undefined (NaN) over part of the joint space


def _clean(x: float, digits: int) -> float:
    return round(x, digits) + 0.0  # + 0.0: no "-0.0" in the printed table


def start_table(spec, fk_kernel, rows: int = START_TABLE_ROWS):
    """(table_q (K, n), table_f (K, 12 or m), rot_weight, near) for the robot ``spec``: K = ``rows``
    draws whose FK is finite (fewer when FK is undefined over most of the joint space).

    fk_kernel: the planned ``fk`` KernelSpec (codegen.kernels). For pose
    tasks table_f holds the rotation row-major then the position; rot_weight = (0.2 * reach)^2
    makes a rotation error of theta rad count like a ~0.28 * reach * theta displacement in the
    ranking (reach = the farthest tabled tool position from the base). near = 1e-4 reach^2: a
    q0 whose pose is nearer its target than this (about 1 % of the reach, or 2 degrees) is kept
    without ranking the table."""
    draws = splitmix64_bits(0)
    fk = python_function(fk_kernel)
    pose = spec.task == "pose"
    out = np.zeros((4, 4)) if pose else np.zeros(spec.task_dim)
    table_q, table_f = [], []
    for _ in range(MAX_DRAWS * rows):
        if len(table_q) == rows:
            break
        q = []
        for j in spec.joints:
            u = next(draws) * UNIT_53
            q.append(min(max(_clean(j.lower + u * (j.upper - j.lower), 4), j.lower), j.upper))
        try:
            fk(np.array(q), out)
        except (ArithmeticError, ValueError):  # e.g. sqrt of a negative: numba would give NaN
            continue
        value = list(out[:3, :3].ravel()) + list(out[:3, 3]) if pose else list(out)
        if all(math.isfinite(v) for v in value):  # a start must have a pose to rank
            table_q.append(q)
            table_f.append([_clean(float(v), 6) for v in value])
    # reach: the farthest tabled tool position (pose) or task value (vector) from the origin
    reach = max((math.sqrt(sum(v * v for v in (f[9:] if pose else f))) for f in table_f), default=1.0)
    reach = max(reach, 1e-3)
    rot_weight = _clean((0.2 * reach) ** 2, 6) if pose else 0.0
    return table_q, table_f, rot_weight, float(f"{1e-4 * reach * reach:.3g}")
