"""Plan the kernels of a model: one sympy.cse per kernel over all its outputs."""
from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp

from ikgen.codegen.printer import to_code


@dataclass
class KernelSpec:
    name: str
    args: tuple            # argument names after q
    doc: str
    temps: list            # [(name, code)]
    stores: list           # [(target, code)]  e.g. ("T_out[0, 3]", "_x4")
    ops: int


def _plan(name, args, doc, outputs):
    """outputs: [(store target, sympy expr)]; exact zeros and constants are stored directly."""
    exprs = [sp.sympify(e) for _, e in outputs]
    # order="none" keeps the outputs' own (deterministic) order; "canonical" re-sorts every
    # subexpression and took 8x longer on 12-joint chains for the same operation count.
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_x"), order="none")
    ops = sum(sp.count_ops(e) for _, e in temps) + sum(sp.count_ops(e) for e in reduced)
    return KernelSpec(name=name, args=args, doc=doc,
                      temps=[(str(s), to_code(e)) for s, e in temps],
                      stores=[(t, to_code(e)) for (t, _), e in zip(outputs, reduced)], ops=int(ops))


def with_joint_trig(kernel: KernelSpec, joint_types) -> KernelSpec:
    """``kernel`` as ``<name>_trig(q, trig, ...)``: the cosine and sine of revolute joint i read
    from trig[n + i] and trig[2 n + i] (n joints; trig: a raw closed-form answer of ik_all, its
    angles then their cosines and sines) instead of computed from q[i], which is still read for
    prismatic joints and any other expression of it. Same statements otherwise: the same values to
    the rounding of the given cosines and sines."""
    n = len(joint_types)

    def swap(code: str) -> str:
        for i, kind in enumerate(joint_types):
            if kind == "revolute":
                code = re.sub(rf"\bmath\.cos\(q{i}\)", f"trig[{n + i}]", code)
                code = re.sub(rf"\bmath\.sin\(q{i}\)", f"trig[{2 * n + i}]", code)
        return code

    return KernelSpec(name=f"{kernel.name}_trig", args=("trig",) + tuple(kernel.args),
                      doc=f"{kernel.name} with the revolute joints' cosines and sines given (ik_all's "
                          f"confirmation of a closed form's roots): trig ({3 * n},) = q, cos q, sin q; the "
                          f"other arguments as for {kernel.name}.",
                      temps=[(name, swap(code)) for name, code in kernel.temps],
                      stores=[(target, swap(code)) for target, code in kernel.stores], ops=kernel.ops)


def plan_kernels(model):
    spec = model.spec
    n, m = spec.dof, len(model.task_values) if spec.task != "pose" else 6
    units = "rad" if all(j.type == "revolute" for j in spec.joints) else "rad (revolute) / m (prismatic)"
    if spec.task == "pose":
        value_name = "T_out"
        value_doc = "T_out: (4, 4) T_base_tool, the tool pose in the base frame (m)"
        value_outputs = [(f"T_out[{i // 3}, {i % 3}]", model.task_values[i]) for i in range(9)]
        value_outputs += [(f"T_out[{i}, 3]", model.task_values[9 + i]) for i in range(3)]
        value_outputs += [(f"T_out[3, {j}]", sp.Integer(1 if j == 3 else 0)) for j in range(4)]
        jac_doc = "J_out: (6, n) geometric Jacobian in the base frame, rows [v (m/unit); omega (rad/unit)]"
    else:
        value_name = "mu_out"
        names = ", ".join(spec.task_names)
        value_doc = f"mu_out: ({m},) task coordinates ({names})"
        value_outputs = [(f"mu_out[{i}]", v) for i, v in enumerate(model.task_values)]
        jac_doc = f"J_out: ({m}, {n}) d(mu)/dq, row i = partial derivatives of {spec.task_names[0]}.. by q"
    jac_outputs = [(f"J_out[{r}, {c}]", model.jacobian[r, c]) for r in range(m) for c in range(n)]
    qdoc = f"q: ({n},) joint values in {units}"
    kernels = [
        _plan("fk", (value_name,), f"Forward kinematics. {qdoc}; {value_doc}.", value_outputs),
        _plan("jacobian", ("J_out",), f"Jacobian. {qdoc}; {jac_doc}.", jac_outputs),
        _plan("fk_jacobian", (value_name, "J_out"),
              f"FK and Jacobian from one shared CSE (the solver's kernel). {qdoc}; {value_doc}; {jac_doc}.",
              value_outputs + jac_outputs),
    ]
    k = len(model.points)
    d = len(model.points[0]) if k else (3 if spec.task != "vector" else min(max(m, 2), 3))
    point_outputs = [(f"P_out[{i}, {j}]", p[j]) for i, p in enumerate(model.points) for j in range(d)]
    kernels.append(_plan("points", ("P_out",), f"Drawable points (joint origins, tool). {qdoc}; "
                         f"P_out: ({k}, {d}) positions (m).", point_outputs))
    return kernels, (k, d)
