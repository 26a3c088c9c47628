"""What generated modules import at run time: the shared loop and the Robot facade (no sympy, and
nothing from ikgen.codegen).

RUNTIME_SHA256 hashes the jitted runtime code that a generated module's cached entry point
compiles in (``ikgen.code_hash.runtime_sha256``). numba's cache of that entry point only notices
changes to the generated file itself, so each generated file records the hash it was built
against and refuses to load against another runtime (rebuild it with ``ikgen build``) instead of
running stale code.
"""
from __future__ import annotations

from ikgen.code_hash import runtime_sha256
from ikgen.errors import StaleGeneratedError
from ikgen.generated_format import FormatError, verify

RUNTIME_SHA256 = runtime_sha256()


def check_module(path: str, module_sha256: str, source: str) -> None:
    """Raise StaleGeneratedError when the generated module at ``path`` differs anywhere from what
    was generated or was built against another runtime, else register it with ikgen.numba_cache
    (run by every generated module as it is imported, before its functions are decorated)."""
    try:
        with open(path, encoding="utf-8") as fh:
            verify(fh.read())
    except UnicodeDecodeError:
        raise StaleGeneratedError(f"{path}: was edited by hand (not UTF-8 text); regenerate it: ikgen build {source}") \
            from None
    except FormatError as exc:
        raise StaleGeneratedError(f"{path}: {exc}; regenerate it: ikgen build {source}") from None
    if module_sha256 != RUNTIME_SHA256:
        raise StaleGeneratedError(
            f"{path}: generated for another ikgen runtime (runtime-sha256 {module_sha256[:12]}, "
            f"this ikgen has {RUNTIME_SHA256[:12]}); regenerate it: ikgen build {source}")
    from ikgen.numba_cache import register  # the module imports numba already; the twin loader does not

    register(path)  # numba's cache files of this module, one set per module name
