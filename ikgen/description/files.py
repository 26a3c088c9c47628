"""Read a robot file's text: a printable path, a size cap before parsing, UTF-8 only."""
from __future__ import annotations

import os

from ikgen.errors import DescriptionError

MAX_FILE_BYTES = 256_000  # a robot file is a few kB; refuse more before parsing (the pure-Python YAML parser is slow)


def read_text(path) -> tuple[str, str]:
    """(source name, text) with size and encoding checks."""
    source = os.path.relpath(path) if os.path.isabs(path) and not os.path.relpath(path).startswith("..") \
        else str(path)
    if not all(ch.isprintable() for ch in str(path)):
        # the path is printed into comments of the generated module: a newline there would
        # turn the rest of the file name into code
        raise DescriptionError(repr(str(path)), "", "file name contains a control character (newline, tab...); "
                               "rename the file")
    try:
        size = os.path.getsize(path)
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None
    if size > MAX_FILE_BYTES:
        raise DescriptionError(source, "", f"file is {size} bytes; robot files larger than "
                               f"{MAX_FILE_BYTES} bytes are refused (a robot file is a few kB)")
    try:
        with open(path, "rb") as fh:
            data = fh.read()
        return source, data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise DescriptionError(source, "", f"file is not UTF-8 text (byte 0x{data[exc.start]:02x} in column "
                               f"{column}); save it as UTF-8", line) from None
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None
