"""sympy -> Python/numba source for one expression (never str(expr) with string replacement)."""
from __future__ import annotations

from sympy.printing.pycode import PythonCodePrinter


class KernelPrinter(PythonCodePrinter):
    """Prints math.* calls and plain float literals that numba compiles to constants."""

    def __init__(self):
        super().__init__({"standard": "python3", "fully_qualified_modules": True})

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Pi(self, expr):
        return "math.pi"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp.is_Integer and exp == 2:
            b = self.parenthesize(base, 100)
            return f"{b}*{b}"
        if exp.is_Integer and exp == -1:
            return f"1.0/{self.parenthesize(base, 100)}"
        return super()._print_Pow(expr, rational=rational)


_PRINTER = KernelPrinter()


def to_code(expr) -> str:
    return _PRINTER.doprint(expr)
