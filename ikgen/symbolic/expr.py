"""Build sympy expressions from checked expression text (see ikgen.description.expr)."""
from __future__ import annotations

import sympy as sp

from ikgen.description.expr import ArithmeticBuilder, parse_expression

_FUNCS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "asin": sp.asin, "acos": sp.acos, "atan": sp.atan,
          "atan2": sp.atan2, "sqrt": sp.sqrt, "exp": sp.exp, "log": sp.log}


class SympyBuilder(ArithmeticBuilder):
    def __init__(self, symbols):
        self.symbols = symbols

    def number(self, value, text):
        if isinstance(value, int):
            return sp.Integer(value)
        # Exact decimal: 0.1 stays 1/10, so pi/2 and 0.5 combine without rounding noise.
        return sp.Rational(repr(value)) if "e" not in repr(value) else sp.Float(value)

    def name(self, name):
        return sp.pi if name == "pi" else self.symbols[name]

    def call(self, func, args):
        return _FUNCS[func](*args)


def to_sympy(text, symbols):
    """sympy expression for ``text`` (number or checked string); names map through ``symbols``."""
    return parse_expression(text, symbols.keys(), SympyBuilder(symbols))
