"""The error hierarchy. Every message is one line: where, what was expected, how to fix it.

The CLI prints ``str(error)`` on stderr and exits 2; a traceback means a bug in ikgen.
"""
from __future__ import annotations

import difflib


class IkgenError(Exception):
    """Root of every error ikgen raises on purpose."""


class DescriptionError(IkgenError):
    """A robot file (YAML or URDF) is malformed or asks for something unsupported."""

    def __init__(self, source: str, field: str, message: str, line: int | None = None):
        self.source = source
        self.field = field
        self.line = line
        where = f"{source}:{line}" if line else source
        field_part = f"{field}: " if field else ""
        super().__init__(f"{where}: {field_part}{message}")


class ExpressionError(IkgenError):
    """An expression string is outside the safe grammar (raised without a file; callers wrap it)."""


class CodegenError(IkgenError):
    """Generation or writing of a module failed."""


class StaleGeneratedError(IkgenError):
    """A generated module does not match its robot file or this ikgen runtime."""


class SolverInputError(IkgenError, ValueError):
    """A solve request (target, guess, options) has the wrong shape, values or type."""


def did_you_mean(word: str, choices) -> str:
    """' (did you mean 'x'?)' for the nearest valid choice, or '' when nothing is close."""
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
