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

from ikgen.runtime.layout import START_TABLE_ROWS

MAX_DRAWS = 8  # draws per row: FK may be undefined (NaN) over part of the joint space

_MASK = (1 << 64) - 1


def _splitmix64(state: int):
    while True:
        state = (state + 0x9E3779B97F4A7C15) & _MASK
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        yield (z ^ (z >> 31)) >> 11  # 53 random bits


def _clean(x: float, digits: int) -> float:
    return round(x, digits) + 0.0  # + 0.0: no "-0.0" in the printed table


def _python_kernel(kernel, n):
    """The planned ``fk`` kernel as a plain Python function (no numba at build time). Only the
    printer's own statements are run: assignments of numeric sympy expressions in q and math.*
    (no docstring, no name or other text from the robot file)."""
    lines = [f"def {kernel.name}(q, {', '.join(kernel.args)}):"]
    lines += [f"    q{i} = q[{i}]" for i in range(n)]
    lines += [f"    {name} = {code}" for name, code in kernel.temps]
    lines += [f"    {target} = {code}" for target, code in kernel.stores]
    namespace = {"math": math}
    exec(compile("\n".join(lines) + "\n", f"<{kernel.name} kernel>", "exec"), namespace)  # noqa: S102 (see above)
    return namespace[kernel.name]


def start_table(spec, fk_kernel, rows: int = START_TABLE_ROWS):
    """(table_q (K, n), table_f (K, 12 or m), rot_weight, near) for the robot ``spec``: K = ``rows``
    draws whose FK is finite (fewer when FK is undefined over most of the joint space).

    fk_kernel: the planned ``fk`` KernelSpec (codegen.kernels). For pose
    tasks table_f holds the rotation row-major then the position; rot_weight = (0.2 * reach)^2
    makes a rotation error of theta rad count like a ~0.28 * reach * theta displacement in the
    ranking (scanned on the UR5: 0.02-0.05 m^2 ranked best; reach = the farthest tabled tool
    position from the base). near = 1e-4 reach^2: a q0 whose pose is nearer its target than this
    (about 1 % of the reach, or 2 degrees) is kept without ranking the table."""
    draws = _splitmix64(0)
    fk = _python_kernel(fk_kernel, spec.dof)
    pose = spec.task == "pose"
    out = np.zeros((4, 4)) if pose else np.zeros(spec.task_dim)
    table_q, table_f = [], []
    for _ in range(MAX_DRAWS * rows):
        if len(table_q) == rows:
            break
        q = []
        for j in spec.joints:
            u = next(draws) * 2.0 ** -53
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
