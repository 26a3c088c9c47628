"""A planned kernel (``codegen.kernels.KernelSpec``) as source text: the jitted function of a
generated module, or a plain Python function to run at build time (no numba)."""
from __future__ import annotations

import math
import re


_JOINT_TRIG = re.compile(r"\bmath\.(sin|cos)\(q(\d+)\)")


def _body(kernel, sin_cos=False) -> list[str]:
    """The kernel's statements: the joints it reads, its temporaries, its stores. sin_cos: the
    sine and cosine of a joint angle read once per joint, ``_s<i>, _c<i> = _sin_cos(q<i>)``
    (runtime/trig.py), in place of each ``math.sin(q<i>)`` / ``math.cos(q<i>)``."""
    codes = [c for _, c in kernel.temps] + [c for _, c in kernel.stores]
    used_q = sorted({int(m) for code in codes for m in re.findall(r"\bq(\d+)\b", code)})
    lines = [f"    q{i} = q[{i}]" for i in used_q]
    temps, stores = kernel.temps, kernel.stores
    if sin_cos:
        angles = sorted({int(m.group(2)) for code in codes for m in _JOINT_TRIG.finditer(code)})
        lines += [f"    _s{i}, _c{i} = _sin_cos(q{i})" for i in angles]
        def once(code):
            return _JOINT_TRIG.sub(lambda m: f"_{m.group(1)[0]}{m.group(2)}", code)
        temps = [(name, once(code)) for name, code in temps]
        stores = [(target, once(code)) for target, code in stores]
    lines += [f"    {name} = {code}" for name, code in temps]
    lines += [f"    {target} = {code}" for target, code in stores]
    return lines


def jitted_source(kernel) -> str:
    """The kernel as it appears in a generated module: ``@numba.njit(cache=True)``, its docstring
    and its statements (the joints' sines and cosines by ``_sin_cos``)."""
    lines = ["@numba.njit(cache=True)", f"def {kernel.name}(q, {', '.join(kernel.args)}):", f'    """{kernel.doc}"""']
    return "\n".join(lines + _body(kernel, sin_cos=True)) + "\n"


def python_function(kernel):
    """The kernel as a plain Python function (build-time numerics, no numba). Only the printer's
    own statements are run: assignments of numeric sympy expressions in q and math.* (no
    docstring, no name or other text from the robot file)."""
    lines = [f"def {kernel.name}(q, {', '.join(kernel.args)}):"] + _body(kernel)
    namespace = {"math": math}
    exec(compile("\n".join(lines) + "\n", f"<{kernel.name} kernel>", "exec"), namespace)  # noqa: S102 (see above)
    return namespace[kernel.name]
