"""Hashes of ikgen's own code that ignore comments, docstrings and layout
(``generated_format.code_sha256``), cached by the files' stats.

``runtime_sha256``: the runtime modules whose code a generated module's cached entry point
compiles in: every ``ikgen/runtime/*.py`` that defines jitted code, found by reading the sources,
and the runtime modules those import. numba's cache of a generated module only notices changes to
that module's own file, so this hash goes into its header and a module refuses to load against
other jitted code.

``generator_sha256``: description/, symbolic/ and codegen/. It keys the cache of generated
modules (``ikgen.load`` of a robot file), so a changed generator regenerates them; it is not
written into generated files, whose freshness the golden test and ``ikgen check --rebuild`` judge.

Parsing the sources costs far more than a module import may, so a hash is kept per process and
in ``<cache>/code-sha256/``, keyed by each scanned file's path, mtime and size; a file modified
within the last seconds is hashed again each time, as an edit within the file system's
timestamp granularity would not change its mtime.
"""
from __future__ import annotations

import ast
import contextlib
import hashlib
import json
import os
import sys
import time

from ikgen.generated_format import code_sha256
from ikgen.errors import IkgenError
from ikgen.loading import cache_dir, check_private, private_cache_dir

PACKAGE = os.path.dirname(os.path.abspath(__file__))
_SCHEME = 1  # part of the cache key: raise it when what a hash covers changes
_RACY_SECONDS = 3.0
_JIT_PACKAGES = ("numba", "llvmlite")
_BLOCKS = tuple(getattr(ast, name) for name in ("If", "Try", "TryStar", "With", "ExceptHandler") if hasattr(ast, name))
_memo: dict = {}


def runtime_sha256() -> str:
    """The hash a generated module records of the jitted runtime code it compiles in."""
    return _cached("runtime", _python_files(os.path.join(PACKAGE, "runtime")), _jitted_runtime_sha256)


def generator_sha256() -> str:
    """The hash of the code that decides a generated module's bytes (cache keys only)."""
    paths = [p for sub in ("description", "symbolic", "codegen") for p in _python_files(os.path.join(PACKAGE, sub))]
    paths.append(os.path.join(PACKAGE, "generated_format.py"))
    return _cached("generator", paths, lambda files: code_sha256((_label(p), _read(p)) for p in files))


def jitted_runtime_modules(paths) -> list[str]:
    """The paths among ``paths`` (ikgen/runtime/*.py) of the modules that define jitted code
    (import numba or llvmlite at module level, or decorate functions with names imported from
    such a module), with every runtime module they import, directly or not; in the order given."""
    by_stem = {os.path.splitext(os.path.basename(p))[0]: p for p in paths}
    deps, bound, jit_import, decorators = {}, {}, {}, {}
    for stem, path in by_stem.items():
        tree = ast.parse(_read(path))
        deps[stem], bound[stem], jit_import[stem] = set(), {}, False
        for stmt in _module_level(tree):
            if isinstance(stmt, ast.Import):
                for alias in stmt.names:
                    jit_import[stem] |= alias.name.split(".")[0] in _JIT_PACKAGES
                    sub = _runtime_submodule(alias.name, by_stem)
                    if sub:
                        deps[stem].add(sub)
            elif isinstance(stmt, ast.ImportFrom):
                base = ("ikgen.runtime" + ("." + stmt.module if stmt.module else "") if stmt.level == 1
                        else stmt.module or "")
                jit_import[stem] |= base.split(".")[0] in _JIT_PACKAGES
                for alias in stmt.names:
                    sub = _runtime_submodule(f"{base}.{alias.name}", by_stem) or _runtime_submodule(base, by_stem)
                    if sub:
                        deps[stem].add(sub)
                        bound[stem][alias.asname or alias.name] = sub
        decorators[stem] = {_root_name(d) for node in ast.walk(tree)
                            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))
                            for d in node.decorator_list}
    jitted = {stem for stem in by_stem if jit_import[stem]}
    grown = True
    while grown:
        grown = False
        for stem in by_stem:
            if stem not in jitted and any(bound[stem].get(name) in jitted for name in decorators[stem]):
                jitted.add(stem)
                grown = True
    selected, todo = set(), list(jitted)
    while todo:
        stem = todo.pop()
        if stem not in selected:
            selected.add(stem)
            todo.extend(deps[stem])
    return [path for stem, path in by_stem.items() if stem in selected]


def _jitted_runtime_sha256(paths) -> str:
    return code_sha256((_label(p), _read(p)) for p in jitted_runtime_modules(paths))


def _module_level(tree):
    """The statements that run when the module is imported (not those inside functions)."""
    todo = list(tree.body)
    while todo:
        stmt = todo.pop(0)
        yield stmt
        if isinstance(stmt, _BLOCKS):
            for field in ("body", "orelse", "finalbody", "handlers"):
                todo.extend(getattr(stmt, field, []))


def _runtime_submodule(dotted: str, by_stem) -> str | None:
    parts = dotted.split(".")
    if len(parts) >= 3 and parts[0] == "ikgen" and parts[1] == "runtime" and parts[2] in by_stem:
        return parts[2]
    if parts == ["ikgen", "runtime"] and "__init__" in by_stem:
        return "__init__"
    return None


def _root_name(node) -> str | None:
    if isinstance(node, ast.Call):
        node = node.func
    while isinstance(node, ast.Attribute):
        node = node.value
    return node.id if isinstance(node, ast.Name) else None


def _python_files(folder) -> list[str]:
    return sorted(os.path.join(folder, name) for name in os.listdir(folder) if name.endswith(".py"))


def _label(path) -> str:
    return os.path.relpath(path, PACKAGE).replace(os.sep, "/")


def _read(path) -> bytes:
    with open(path, "rb") as fh:
        return fh.read()


def _cached(kind, paths, compute) -> str:
    """compute(paths), remembered in this process and in the cache folder under the files' stats."""
    try:
        stats = [(_label(p), st.st_mtime_ns, st.st_size) for p, st in ((p, os.stat(p)) for p in paths)]
    except OSError:
        return compute(paths)
    key = json.dumps([_SCHEME, kind, list(sys.version_info[:2]), PACKAGE, stats])
    if key in _memo:
        return _memo[key]
    store = os.path.join(cache_dir(), "code-sha256",
                         f"{kind}-{hashlib.sha256(PACKAGE.encode()).hexdigest()[:16]}.json")
    try:
        check_private(store)  # a hash others could write would let a stale module pass for fresh
        with open(store, encoding="utf-8") as fh:
            entry = json.load(fh)
        if entry.get("key") == key and isinstance(entry.get("sha256"), str):
            _memo[key] = entry["sha256"]
            return entry["sha256"]
    except (OSError, ValueError, IkgenError):
        pass
    value = compute(paths)
    newest = max((mtime for _, mtime, _ in stats), default=0)
    if time.time_ns() - newest > _RACY_SECONDS * 1e9:
        _memo[key] = value
        _store(store, {"key": key, "sha256": value})
    return value


def _store(path, entry) -> None:
    """Write the cache entry atomically; a cache folder that cannot be written (or that others
    can write) is no error: the hash is computed again next time."""
    import tempfile  # only on a cache miss: a module import should not pay for it

    try:
        folder = private_cache_dir(os.path.basename(os.path.dirname(path)))
        fd, tmp = tempfile.mkstemp(prefix=".code-sha256-", suffix=".tmp", dir=folder)
    except (OSError, IkgenError):
        return
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(entry, fh)
        os.replace(tmp, path)
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
