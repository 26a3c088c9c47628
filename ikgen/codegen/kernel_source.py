"""A planned kernel (``codegen.kernels.KernelSpec``) as source text: the jitted function of a
generated module, or a plain Python function to run at build time (no numba)."""
from __future__ import annotations

import math
import re


def _body(kernel) -> list[str]:
    """The kernel's statements: the joints it reads, its temporaries, its stores."""
    used_q = sorted({int(m) for code in [c for _, c in kernel.temps] + [c for _, c in kernel.stores]
                     for m in re.findall(r"\bq(\d+)\b", code)})
    lines = [f"    q{i} = q[{i}]" for i in used_q]
    lines += [f"    {name} = {code}" for name, code in kernel.temps]
    lines += [f"    {target} = {code}" for target, code in kernel.stores]
    return lines


def jitted_source(kernel) -> str:
    """The kernel as it appears in a generated module: ``@numba.njit(cache=True)``, its docstring
    and its statements."""
    lines = ["@numba.njit(cache=True)", f"def {kernel.name}(q, {', '.join(kernel.args)}):", f'    """{kernel.doc}"""']
    return "\n".join(lines + _body(kernel)) + "\n"


def python_function(kernel):
    """The kernel as a plain Python function (build-time numerics, no numba). Only the printer's
    own statements are run: assignments of numeric sympy expressions in q and math.* (no
    docstring, no name or other text from the robot file)."""
    lines = [f"def {kernel.name}(q, {', '.join(kernel.args)}):"] + _body(kernel)
    namespace = {"math": math}
    exec(compile("\n".join(lines) + "\n", f"<{kernel.name} kernel>", "exec"), namespace)  # noqa: S102 (see above)
    return namespace[kernel.name]
