"""Finding and importing generated modules: the cache folder, module names, reading a generated
file and importing it by path. No sympy and no numba here: both the JIT path (``ikgen.load``) and
the compiled twin (``ikgen.runtime.twin``) start from these.

What the cache holds is imported (Python code, numba's pickles, twin extensions), so nothing in
it is trusted unless it belongs to this user and no one else can write it (``check_private``);
folders ikgen creates there get that mode whatever the umask (``private_cache_dir``)."""
from __future__ import annotations

import hashlib
import importlib
import importlib.util
import itertools
import os
import shlex
import stat
import sys

from ikgen.errors import IkgenError, StaleGeneratedError
from ikgen.generated_format import FormatError, Header, verify


def cache_dir() -> str:
    """$IKGEN_CACHE_DIR, else $XDG_CACHE_HOME/ikgen, else ~/.cache/ikgen."""
    return os.environ.get("IKGEN_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "ikgen")


def private_cache_dir(*parts: str) -> str:
    """The cache folder, or its sub-folder ``parts``: created when missing (with no write access
    for others whatever the umask) and checked with ``check_private``, each level."""
    folder = cache_dir()
    for folder in itertools.accumulate(parts, os.path.join, initial=folder):
        if not os.path.isdir(folder):
            try:
                os.makedirs(folder, exist_ok=True)
                os.chmod(folder, 0o755)
            except OSError as exc:
                raise IkgenError(f"{folder}: cannot create the cache folder: {exc.strerror}; set IKGEN_CACHE_DIR "
                                 "to a folder of your own") from None
        check_private(folder)
    return folder


def check_cache_entry(path) -> None:
    """check_private for a generated module in the cache folder, the folder, the __pycache__
    folder in it (created here, so that neither Python nor numba creates it with the umask's
    mode) and the module's bytecode and numba cache files there: each is loaded on import."""
    pycache = private_cache_dir("__pycache__")
    check_private(path)
    stem = os.path.splitext(os.path.basename(path))[0] + "."
    with os.scandir(pycache) as entries:
        for entry in entries:
            if entry.name.startswith(stem):
                check_private(entry.path)


def check_private(path) -> None:
    """IkgenError unless ``path`` (a cache folder or file ikgen is about to trust) belongs to this
    user and no one else can write it: what the cache holds is imported, so whoever can write it
    could run code in every program that loads a robot."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise IkgenError(f"{path}: cannot read: {exc.strerror}") from None
    if st.st_uid != os.getuid():
        raise IkgenError(f"{path}: belongs to another user (uid {st.st_uid}); ikgen imports only cache files it "
                         "wrote: set IKGEN_CACHE_DIR to a folder of your own")
    if stat.S_IMODE(st.st_mode) & 0o022:
        raise IkgenError(f"{path}: can be written by other users, so ikgen imports nothing from it; "
                         f"run: chmod go-w {shlex.quote(os.fspath(path))}")


def cache_path(name: str, *key_parts: str) -> str:
    """Where the cache keeps the generated module of robot ``name`` under the given key."""
    key = hashlib.sha256("|".join(key_parts).encode()).hexdigest()[:16]
    return os.path.join(cache_dir(), f"{name}_{key}.py")


def module_name(path) -> str:
    """The name ``ikgen.load`` imports the file at ``path`` under. A file that is importable as
    ``<package>.<stem>`` (e.g. generated.ur5) keeps that name, so it shares numba's cache files
    with ``from generated import ur5`` (numba keeps one set per module name: ikgen.numba_cache);
    any other file gets a name derived from its absolute path, the same in every process."""
    path = os.path.abspath(path)
    folder, stem = os.path.split(os.path.splitext(path)[0])
    package = os.path.basename(folder)
    if os.path.exists(os.path.join(folder, "__init__.py")) and package.isidentifier():
        try:
            spec = importlib.util.find_spec(package)
        except (ImportError, ValueError):
            spec = None
        if spec is not None and spec.submodule_search_locations and any(
                os.path.abspath(loc) == folder for loc in spec.submodule_search_locations):
            return f"{package}.{stem}"
    return "ikgen_generated_" + hashlib.sha256(path.encode()).hexdigest()[:12] + "_" + stem


MAX_GENERATED_BYTES = 16 << 20  # far above any generated module (64 joints); a bound on what is read


def read_text(path) -> str:
    """The text of a generated file (universal newlines); IkgenError when it cannot be read or
    is not a regular file (a FIFO or device is refused without blocking or reading it) or is too
    large, StaleGeneratedError when it is not UTF-8."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise IkgenError(f"{path}: cannot read: {exc.strerror}") from None
    with open(fd, "rb") as fh:
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise IkgenError(f"{path}: not a regular file; a generated module is one (delete it and run: "
                                 "ikgen build)")
            data = fh.read(MAX_GENERATED_BYTES + 1)
        except OSError as exc:
            raise IkgenError(f"{path}: cannot read: {exc.strerror}") from None
    if len(data) > MAX_GENERATED_BYTES:
        raise IkgenError(f"{path}: larger than {MAX_GENERATED_BYTES >> 20} MB, so not a generated module")
    try:
        return data.decode("utf-8").replace("\r\n", "\n").replace("\r", "\n")
    except UnicodeDecodeError:
        raise StaleGeneratedError(f"{path}: was edited by hand (not UTF-8 text); regenerate it with ikgen build") \
            from None


def read_generated(path) -> tuple[str, Header]:
    """(text, header) of an intact generated module file; StaleGeneratedError when it has no ikgen
    header, is of another format or differs anywhere from what was generated."""
    path = os.fspath(path)
    text = read_text(path)
    try:
        return text, verify(text)
    except FormatError as exc:
        raise StaleGeneratedError(f"{path}: {exc}; regenerate it with ikgen build") from None


def import_generated(path):
    """Import a generated module file, checking it first. -> module"""
    path = os.fspath(path)
    _, header = read_generated(path)
    name = module_name(path)
    module = sys.modules.get(name)
    if module is not None and os.path.abspath(getattr(module, "__file__", "") or "") == os.path.abspath(path) \
            and getattr(module, "IKGEN_FILE_SHA256", header.file_sha256) == header.file_sha256:
        module.IKGEN_FILE_SHA256 = header.file_sha256
        return module
    if "." in name:  # importable from its package: import it the ordinary way, under that name
        sys.modules.pop(name, None)
        module = importlib.import_module(name)
    else:
        module_spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[name] = module
        try:
            module_spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
    module.IKGEN_FILE_SHA256 = header.file_sha256  # which file this module object was imported from
    return module
