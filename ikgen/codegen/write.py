"""Write generated files atomically, and only when their bytes change."""
from __future__ import annotations

import os
import tempfile

from ikgen.errors import CodegenError


def write_if_changed(path: str, text: str) -> bool:
    """Write ``text`` to ``path`` via a temporary file + rename; True when the file changed.

    An interrupted write leaves the previous file intact; an unchanged file is not touched
    (its mtime stays, so numba's cache and editors stay quiet)."""
    data = text.encode()
    try:
        with open(path, "rb") as fh:
            if fh.read() == data:
                return False
    except FileNotFoundError:
        pass
    except OSError as exc:
        raise CodegenError(f"{path}: cannot read: {exc.strerror}") from None
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".ikgen-", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise CodegenError(f"{path}: cannot write: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise CodegenError(f"{path}: cannot write: {exc.strerror}") from None
        raise
    return True
