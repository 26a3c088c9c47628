"""A small progress bar on stderr, shown only to a person watching a terminal.

    with Progress("build", enabled=not quiet) as progress:
        api.build(paths, progress=progress)       # progress(i, total, label) before item i

Nothing is written when the stream is not a TTY (pipes, CI logs, tests) or when disabled,
so scripted output stays byte-for-byte the same. The bar is erased when the work ends.
"""
from __future__ import annotations

import sys


class Progress:
    """Callable ``progress(i, total, label="")``: item ``i`` (0-based) of ``total`` is starting."""

    def __init__(self, title: str, stream=None, enabled: bool = True, width: int = 24):
        self.title = title
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(enabled and isatty is not None and isatty())
        self.width = width
        self._shown = 0  # length of the line on screen, to erase it

    def __call__(self, i: int, total: int, label: str = "") -> None:
        if not self.enabled or total <= 0:
            return
        frac = min(max(i / total, 0.0), 1.0)
        filled = int(round(frac * self.width))
        line = f"{self.title} [{'#' * filled}{'.' * (self.width - filled)}] {i}/{total}"
        if label:
            line += f" {label}"
        pad = max(self._shown - len(line), 0)
        self.stream.write("\r" + line + " " * pad)
        self.stream.flush()
        self._shown = len(line)

    def close(self) -> None:
        """Erase the bar (the caller prints its own summary)."""
        if self.enabled and self._shown:
            self.stream.write("\r" + " " * self._shown + "\r")
            self.stream.flush()
            self._shown = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
