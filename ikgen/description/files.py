"""Read a robot file's text: a printable path, a regular file only, a size cap before parsing, UTF-8 only."""
from __future__ import annotations

import os
import stat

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
    data = _read_capped(path, source)
    try:
        return source, data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise DescriptionError(source, "", f"file is not UTF-8 text (byte 0x{data[exc.start]:02x} in column "
                               f"{column}); save it as UTF-8", line) from None


def _read_capped(path, source) -> bytes:
    """The bytes of a regular file (after following symlinks) of at most MAX_FILE_BYTES.

    The file is opened without blocking and checked on the open descriptor, so a FIFO or device
    (or a symlink to one, or a file swapped for one after a check) is refused instead of read,
    and at most MAX_FILE_BYTES + 1 bytes are read whatever its size said (a file that grows)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise DescriptionError(source, "", f"is not a regular file ({_kind(info.st_mode)}); give the path "
                                   "of a robot file")
        if info.st_size > MAX_FILE_BYTES:
            raise DescriptionError(source, "", f"file is {info.st_size} bytes; robot files larger than "
                                   f"{MAX_FILE_BYTES} bytes are refused (a robot file is a few kB)")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        chunks, left = [], MAX_FILE_BYTES + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 16))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > MAX_FILE_BYTES:
        raise DescriptionError(source, "", f"file is more than {MAX_FILE_BYTES} bytes (it grew while being "
                               f"read); robot files larger than {MAX_FILE_BYTES} bytes are refused")
    return data


def _kind(mode) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a plain file"
