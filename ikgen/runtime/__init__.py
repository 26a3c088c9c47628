"""What generated modules import at run time: the shared loop and the Robot facade (no sympy).

RUNTIME_SHA256 hashes the jitted sources that a generated module's cached entry point
compiles in. numba's cache of that entry point only notices changes to the generated file
itself, so each generated file records the hash it was built against and refuses to load
against another runtime (rebuild it with ``ikgen build``) instead of running stale code.
"""
from __future__ import annotations

import hashlib
import os

from ikgen.errors import StaleGeneratedError

_JITTED_SOURCES = ("_numba_ext.py", "angles.py", "closed_form.py", "codes.py", "joint_space.py", "layout.py", "linalg.py",
                   "lie.py", "loop.py", "rotations.py", "steps.py")


def _runtime_sha256() -> str:
    digest = hashlib.sha256()
    here = os.path.dirname(os.path.abspath(__file__))
    for name in _JITTED_SOURCES:
        with open(os.path.join(here, name), "rb") as fh:
            digest.update(name.encode() + b"\0" + fh.read() + b"\0")
    return digest.hexdigest()


RUNTIME_SHA256 = _runtime_sha256()


def check_module(path: str, module_sha256: str, source: str) -> None:
    """Raise StaleGeneratedError when the generated module at ``path`` was edited by hand or was
    built against another runtime (run by every generated module as it is imported: ~0.1 ms)."""
    from ikgen.codegen.header import body_matches, parse_header

    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    header = parse_header(text)
    if header is None or not body_matches(text, header):
        raise StaleGeneratedError(f"{path}: was edited by hand (body-sha256 mismatch); "
                                  f"regenerate it: ikgen build {source}")
    if module_sha256 != RUNTIME_SHA256:
        raise StaleGeneratedError(
            f"{path}: generated for another ikgen runtime (runtime-sha256 {module_sha256[:12]}, "
            f"this ikgen has {RUNTIME_SHA256[:12]}); regenerate it: ikgen build {source}")
