"""Safe parsing of the arithmetic expressions a robot file may contain.

A robot file is data: nothing in it may ever run code. Expressions are parsed with
``ast.parse(mode="eval")`` (which only builds a tree, it executes nothing) and every node is
checked against a whitelist before anything else sees it; there is no ``eval``, no ``sympify``
of raw text. The same walker builds the sympy expression later (``ikgen.symbolic.expr``), so
what was validated is exactly what gets built.
"""
from __future__ import annotations

import ast
import math
import operator

from ikgen._text import clip
from ikgen.errors import ExpressionError, did_you_mean

#: Functions an expression may call, name -> number of arguments.
FUNCTIONS = {
    "sin": 1, "cos": 1, "tan": 1, "asin": 1, "acos": 1, "atan": 1, "atan2": 2,
    "sqrt": 1, "exp": 1, "log": 1,
}
#: Named constants an expression may use.
CONSTANTS = ("pi",)

MAX_LENGTH = 2000      # characters; a robot's longest real expression is a few hundred
MAX_NODES = 400        # AST nodes
MAX_DEPTH = 40         # nesting of operations
MAX_EXPONENT = 16      # |p| in x**p; p must be a number (x**1e9 would blow up sympy); also bounds the
                       # product of nested exponents, so (x**16)**16 is refused like x**256
MAX_MAGNITUDE = 1e12   # |literal|
MAX_FACTORS = 12       # factors of one product (a*b/c...): sympy differentiates a product of k in ~k**2
MAX_EXP_LOG_NESTING = 3  # exp/log calls inside one another: exp(exp(exp(exp(x)))) overflows for x > 0.7

_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_UNOPS = {ast.UAdd: "+", ast.USub: "-"}


class Builder:
    """Callbacks that turn checked nodes into values; the default builds nothing (validation)."""

    def number(self, value, text):
        return None

    def name(self, name):
        return None

    def call(self, func, args):
        return None

    def binop(self, op, left, right):
        return None

    def unop(self, op, operand):
        return None


#: What an unknown name is said to be instead, by default (expressions over joints).
NAMES_HINT = "a joint variable, a parameter or pi"


def parse_expression(text, allowed_names, builder: Builder | None = None, names_hint=NAMES_HINT):
    """Check ``text`` against the grammar and build it with ``builder``.

    ``allowed_names``: symbols the expression may use besides ``pi``; ``names_hint`` says what
    they are in the error for an unknown name. Raises :class:`ExpressionError` with a one-line
    reason (no file; the caller adds where).
    """
    builder = builder or Builder()
    if isinstance(text, bool):
        raise ExpressionError(f"expected a number or an expression string, found {text!r}")
    if isinstance(text, (int, float)):
        return _number(float(text) if isinstance(text, float) else text, repr(text), builder)
    if not isinstance(text, str):
        raise ExpressionError(f"expected a number or an expression string, found {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression is {len(text)} characters long; at most {MAX_LENGTH} are allowed")
    if not text.strip():
        raise ExpressionError("expression is empty")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except (SyntaxError, ValueError) as exc:
        raise ExpressionError(f"cannot parse expression {text!r}: {getattr(exc, 'msg', exc)}") from None
    except (RecursionError, MemoryError):
        raise ExpressionError("expression is nested too deeply") from None
    count = sum(1 for _ in ast.walk(tree))
    if count > MAX_NODES:
        raise ExpressionError(f"expression has {count} parts; at most {MAX_NODES} are allowed")
    ctx = _Context(set(allowed_names), builder, text, names_hint)
    result = _walk(tree.body, ctx, 0, 1.0)
    _check_growth(tree.body, text)
    return result


def _check_growth(node, text):
    """Refuse products and exp/log towers that would make building the robot slow or its values
    overflow; ``node`` has passed :func:`_walk`."""
    factors = max((_factors(n) for n in ast.walk(node) if _is_product(n)), default=1)
    if factors > MAX_FACTORS:
        raise ExpressionError(f"a product of {factors} factors in {text!r}; at most {MAX_FACTORS} are allowed "
                              "(name a part as a parameter, or write fewer factors)")
    nesting = _exp_log_nesting(node)
    if nesting > MAX_EXP_LOG_NESTING:
        raise ExpressionError(f"exp/log calls nested {nesting} deep in {text!r}; at most {MAX_EXP_LOG_NESTING} "
                              "are allowed (exp(exp(exp(exp(x)))) overflows for x > 0.7)")


def _is_product(node):
    return isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Mult, ast.Div))


def _factors(node):
    """Factors of the product ``node`` once sympy flattens it: a*(b*c)/d has 4."""
    if _is_product(node):
        return _factors(node.left) + _factors(node.right)
    if isinstance(node, ast.UnaryOp):
        return _factors(node.operand)
    return 1


def _exp_log_nesting(node):
    inner = max((_exp_log_nesting(child) for child in ast.iter_child_nodes(node)), default=0)
    is_exp_log = isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("exp", "log")
    return inner + 1 if is_exp_log else inner


class _Context:
    __slots__ = ("allowed", "builder", "text", "names_hint")

    def __init__(self, allowed, builder, text, names_hint):
        self.allowed = allowed
        self.builder = builder
        self.text = text
        self.names_hint = names_hint


def _number(value, text, builder):
    if isinstance(value, float) and not math.isfinite(value):
        raise ExpressionError(f"number {text} is not finite")
    if abs(value) > MAX_MAGNITUDE:
        raise ExpressionError(f"number {text} is larger than {MAX_MAGNITUDE:g} in magnitude")
    return builder.number(value, text)


def _walk(node, ctx, depth, power):
    """``power``: product of the exponents this node sits under (bounds (x**16)**16)."""
    text, allowed, builder = ctx.text, ctx.allowed, ctx.builder
    if depth > MAX_DEPTH:
        raise ExpressionError(f"expression {text!r} is nested more than {MAX_DEPTH} levels deep")
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ExpressionError(f"only numbers may appear as literals, found {value!r} in {text!r}")
        return _number(value, ast.get_source_segment(text.strip(), node) or repr(value), builder)
    if isinstance(node, ast.Name):
        if node.id in allowed or node.id in CONSTANTS:
            return builder.name(node.id)
        if node.id in FUNCTIONS:
            raise ExpressionError(f"function '{node.id}' must be called, as in {node.id}(x), in {text!r}")
        raise ExpressionError(
            f"unknown name '{node.id}' in {text!r}; expected {ctx.names_hint}"
            + did_you_mean(node.id, sorted(allowed) + list(CONSTANTS))
        )
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        op = _BINOPS[type(node.op)]
        base_power = power
        if op == "**":
            exponent = node.right
            sign = 1
            if isinstance(exponent, ast.UnaryOp) and type(exponent.op) in _UNOPS:
                sign = -1 if isinstance(exponent.op, ast.USub) else 1
                exponent = exponent.operand
            if not (isinstance(exponent, ast.Constant) and isinstance(exponent.value, (int, float))
                    and not isinstance(exponent.value, bool)):
                raise ExpressionError(f"exponents must be numbers, in {text!r}")
            if abs(exponent.value) > MAX_EXPONENT:
                raise ExpressionError(
                    f"exponent {sign * exponent.value} is too large (at most {MAX_EXPONENT}) in {text!r}")
            base_power = power * max(1.0, abs(float(exponent.value)))
            if base_power > MAX_EXPONENT:
                raise ExpressionError(
                    f"nested exponents multiply to {base_power:g} (at most {MAX_EXPONENT}) in {text!r}")
        left = _walk(node.left, ctx, depth + 1, base_power)
        right = _walk(node.right, ctx, depth + 1, power)
        return builder.binop(op, left, right)
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNOPS:
        return builder.unop(_UNOPS[type(node.op)], _walk(node.operand, ctx, depth + 1, power))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            what = node.func.id if isinstance(node.func, ast.Name) else _snippet(node.func)
            raise ExpressionError(
                f"call of '{what}' is not allowed in {text!r}; allowed functions: {', '.join(FUNCTIONS)}")
        if node.keywords:
            raise ExpressionError(f"keyword arguments are not allowed, in {text!r}")
        if len(node.args) != FUNCTIONS[node.func.id]:
            raise ExpressionError(
                f"{node.func.id} takes {FUNCTIONS[node.func.id]} argument(s) in {text!r}")
        args = [_walk(a, ctx, depth + 1, power) for a in node.args]
        return builder.call(node.func.id, args)
    if isinstance(node, (ast.BinOp, ast.UnaryOp)):
        symbol = _OTHER_OPS.get(type(node.op), type(node.op).__name__)
        kind = f"operator {symbol}" + (" (use ** for powers)" if symbol == "^" else "")
    else:
        kind = _KINDS.get(type(node).__name__, type(node).__name__)
    raise ExpressionError(f"{kind} is not allowed in {text!r}; use numbers, names, + - * / ** and "
                          f"the functions {', '.join(FUNCTIONS)}")


_OTHER_OPS = {ast.FloorDiv: "//", ast.Mod: "%", ast.MatMult: "@", ast.BitXor: "^", ast.BitAnd: "&",
              ast.BitOr: "|", ast.LShift: "<<", ast.RShift: ">>", ast.Not: "not", ast.Invert: "~"}
_KINDS = {"Compare": "a comparison", "IfExp": "a conditional (if/else)", "Attribute": "attribute access (.)",
          "Subscript": "a subscript ([...])", "ListComp": "a comprehension", "SetComp": "a comprehension",
          "DictComp": "a comprehension", "GeneratorExp": "a comprehension", "JoinedStr": "an f-string",
          "NamedExpr": "an assignment (:=)", "Lambda": "a lambda", "BoolOp": "and/or", "Tuple": "a tuple",
          "List": "a list", "Dict": "a dict", "Set": "a set", "Starred": "unpacking (*)", "Await": "await",
          "Yield": "yield", "YieldFrom": "yield", "Slice": "a slice"}


def _snippet(node, limit=40):
    """Short source text of an AST node for messages (never an ast.dump)."""
    try:
        out = ast.unparse(node)
    except Exception:  # noqa: BLE001 - only for the message
        out = type(node).__name__
    return clip(out, limit)


class ArithmeticBuilder(Builder):
    """Combines values with Python's own operators (floats and sympy expressions alike)."""

    _BINARY = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv, "**": operator.pow}

    def binop(self, op, left, right):
        return self._BINARY[op](left, right)

    def unop(self, op, operand):
        return -operand if op == "-" else operand


class _FloatBuilder(ArithmeticBuilder):
    """Evaluates a checked expression to a float (limits, numeric parameters)."""

    _FUNCS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos,
              "atan": math.atan, "atan2": math.atan2, "sqrt": math.sqrt, "exp": math.exp, "log": math.log}

    def __init__(self, values):
        self.values = values

    def number(self, value, text):
        return float(value)

    def name(self, name):
        return math.pi if name == "pi" else float(self.values[name])

    def call(self, func, args):
        return self._FUNCS[func](*args)


CONSTANT_HINT = "a number, a parameter or pi (joint variables are not allowed here)"


def evaluate(text, values=None) -> float:
    """The float value of a constant expression such as ``-2*pi/3`` (names from ``values``)."""
    values = values or {}
    try:
        result = parse_expression(text, values.keys(), _FloatBuilder(values), names_hint=CONSTANT_HINT)
    except (ZeroDivisionError, OverflowError, ValueError) as exc:
        if isinstance(exc, ExpressionError):
            raise
        raise ExpressionError(f"cannot evaluate {text!r}: {_math_reason(exc)}") from None
    if isinstance(result, complex) or not math.isfinite(result):
        raise ExpressionError(f"{text!r} does not evaluate to a finite real number")
    return float(result)


def _math_reason(exc):
    if isinstance(exc, ZeroDivisionError):
        return "division by zero"
    if isinstance(exc, OverflowError):
        return "the result is too large"
    return "outside the domain of a function (sqrt or log of a negative number, asin/acos beyond 1?)"


class _ConstantFolder(_FloatBuilder):
    """Evaluates every constant part of an expression (None for parts that depend on a joint)."""

    def name(self, name):
        if name == "pi" or name in self.values:
            return super().name(name)
        return None

    def _checked(self, result):
        if isinstance(result, complex) or math.isnan(result):
            raise ValueError("not a real number")
        if math.isinf(result):
            raise OverflowError("too large")
        return result

    def call(self, func, args):
        return None if any(a is None for a in args) else self._checked(super().call(func, args))

    def binop(self, op, left, right):
        if op == "/" and right is not None and right == 0:
            raise ZeroDivisionError
        if left is None or right is None:
            return None
        return self._checked(super().binop(op, left, right))

    def unop(self, op, operand):
        return None if operand is None else super().unop(op, operand)


def check_constants(text, names, values) -> None:
    """Raise ExpressionError when a constant part of ``text`` (numbers, parameters, pi) has no
    finite real value, e.g. ``1/0``, ``log(0)``, ``x/0`` or ``sqrt(-1)*x``: sympy would turn it
    into nan or zoo and the generated kernels would compute NaN for every q."""
    folder = _ConstantFolder(values)
    try:
        parse_expression(text, set(names) | set(values), folder)
    except (ZeroDivisionError, OverflowError, ValueError) as exc:
        if isinstance(exc, ExpressionError):
            raise
        raise ExpressionError(f"{text!r} has a constant part with no finite value: {_math_reason(exc)}") from None
