"""Message helpers shared by every layer: errors are one line, and a value quoted in one is short.
Imports nothing from ikgen (the bottom of the import graph, beside errors.py)."""
from __future__ import annotations


def clip(text: str, limit: int = 80) -> str:
    """text cut to at most ``limit`` characters, the cut marked by a trailing '...'."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def short_repr(value, limit: int = 80) -> str:
    """repr(value), clipped to ``limit`` characters: how a message quotes what it was given."""
    return clip(repr(value), limit)


def one_line(text: str) -> str:
    """text with newlines and other unprintable characters escaped (a message is one line)."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)
