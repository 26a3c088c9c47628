"""Checks of a built KinematicModel that the generated kernels compute finite numbers.

A chain's expressions share their subexpressions: as trees they grow exponentially with the
chain length, as graphs linearly. Every walk here visits each distinct subexpression once, so a
check costs what CSE costs, not what the tree would.
"""
from __future__ import annotations

import sympy as sp

from ikgen.description.rules import MAX_CONSTANT
from ikgen.errors import DescriptionError

_NONFINITE = (sp.nan, sp.zoo, sp.oo, -sp.oo)


def distinct_subexpressions(expr, seen):
    """Each subexpression of ``expr`` not yet in ``seen`` (which it grows), each once."""
    todo = [expr]
    while todo:
        node = todo.pop()
        if node in seen:
            continue
        seen.add(node)
        yield node
        todo.extend(node.args)


def _problem(expr, seen):
    """'nonfinite', a too-large sympy number, or None for the first bad constant in ``expr``."""
    for node in distinct_subexpressions(expr, seen):
        if node in _NONFINITE:
            return "nonfinite"
        if node.is_Number and abs(node) > MAX_CONSTANT:
            return node
    return None


def _too_large(value):
    return (f"holds the constant {str(sp.Float(value, 3)).lower()}, beyond +-{MAX_CONSTANT:g}; float64 code would "
            "overflow with it - use smaller parameters or literals")


def check_finite(model):
    """Raise DescriptionError when a task value or Jacobian entry holds nan, infinity or a
    constant too large for float64 arithmetic: sympy folds a/(b - b) into nan and L*a*L with
    L = 1e200 into 1e400*a, and such a kernel computes no finite number for any q."""
    spec = model.spec
    names = spec.task_names if spec.form == "fk" else None
    seen = set()
    for i, expr in enumerate(model.task_values):
        problem = _problem(expr, seen)
        if problem is not None:
            field = f"fk.{names[i]}" if names else "chain"
            message = ("simplifies to a non-finite value (nan or infinity, e.g. a division by zero) for every "
                       "joint value; fix the expression") if problem == "nonfinite" else _too_large(problem)
            raise DescriptionError(spec.source, field, message)
    rows, cols = model.jacobian.shape
    for r in range(rows):
        for c in range(cols):
            problem = _problem(model.jacobian[r, c], seen)
            if problem is not None:
                field = f"fk.{names[r]}" if names else "chain"
                message = (f"its derivative by joint {c} is non-finite (nan or infinity) for every joint value; "
                           "fix the expression") if problem == "nonfinite" else _too_large(problem)
                raise DescriptionError(spec.source, field, message)
    for point in model.points:
        for expr in point:
            problem = _problem(expr, seen)
            if problem is not None and problem != "nonfinite":
                raise DescriptionError(spec.source, "points", _too_large(problem))


MAX_EXPANDED_TERMS = 2000   # terms one sympy expand may produce
MAX_EXPANDED_TERMS_TOTAL = 10_000   # and all of one robot's periodicity checks together
_TERMS_CAP = 10**12


def expanded_terms(expr) -> int:
    """An upper bound on the number of terms ``sp.expand(expr)`` produces (sums add, products
    multiply, a sum of t terms to the power k has at most C(k + t - 1, t - 1)), computed over
    the distinct subexpressions only; function arguments count as what expanding them costs."""
    memo = {}
    todo = [(expr, False)]
    while todo:                      # post-order: every argument is counted before its parent
        node, ready = todo.pop()
        if node in memo:
            continue
        if ready:
            memo[node] = min(_node_terms(node, memo), _TERMS_CAP)
            continue
        todo.append((node, True))
        todo.extend((a, False) for a in node.args if a not in memo)
    return memo[expr]


def _node_terms(node, memo):
    args = [memo[a] for a in node.args]
    if not args:
        return 1
    if node.is_Add:
        return sum(args)
    if node.is_Mul:
        out = 1
        for t in args:
            out = min(out * t, _TERMS_CAP)
        return out
    if node.is_Pow:
        base, exponent = node.args
        if exponent.is_Integer and memo[base] > 1:
            k, t = abs(int(exponent)), memo[base]
            return _multinomial_terms(k, t)
        return max(args)
    return max(1, max(args))


def _multinomial_terms(k, t):
    """C(k + t - 1, t - 1) (monomials of degree k in t terms), capped."""
    if k > 10_000:
        return _TERMS_CAP
    out = 1
    for i in range(1, min(k, t - 1) + 1):
        out = out * (max(k, t - 1) + i) // i
        if out > _TERMS_CAP:
            return _TERMS_CAP
    return out
