"""Compiled twins: a generated module's kernels compiled ahead of time into a Python extension,
loaded here without numba (the compiler is ``ikgen.twin_build``).

numba's cached JIT still costs a new process ``import numba`` and the loading of its cache on
the first call. A compiled twin is the same jitted code (the module's ``solve_into``, ``fk``,
``jacobian``, ``fk_jacobian``, ``points`` and the facade's checks) compiled once by
``numba.pycc`` into an extension module in the cache; a process that loads it imports only numpy
and the extension.

    ikgen compile generated/ur5.py                      # once, or on first use:
    robot = ikgen.load("generated/ur5.py", compiled=True)

A twin lives in ``<cache>/compiled/<name>_<key>/`` with a ``meta.json`` of the module's
constants. The key hashes the generated file, the ikgen runtime and the Python ABI, so a rebuilt
robot (another link length) or another ikgen gets a new twin, never a stale one. The folders,
meta.json and the extension must belong to this user with no write access for others, and
meta.json must hold every constant with its type, or the twin is refused in one line. ``ik_batch``
(numba's parallel code, which pycc cannot compile) and any attribute the twin does not carry are
taken from the generated module itself, imported with numba on first use.

The extension's functions trust their arguments (no type dispatch): ``CompiledModule`` exposes
checked wrappers with the generated module's names; ``Robot`` calls the unchecked ones with
arrays it made itself.
"""
from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import json
import os
import subprocess
import sys

import numpy as np

from ikgen.errors import IkgenError
from ikgen.loading import cache_dir, check_private, import_generated, read_generated
from ikgen.runtime import RUNTIME_SHA256
from ikgen.runtime.robot import Robot

TWIN_FORMAT = 2
META = "meta.json"
# constants of a generated module that the facade (and users) read; the start table and the
# kernels' layout offsets are compiled into the extension
CONSTANTS = ("FORMAT_VERSION", "NAME", "SOURCE", "SOURCE_SHA256", "RUNTIME_SHA256", "DESCRIPTION", "DOF",
             "JOINT_NAMES", "JOINT_TYPES", "HOLD_AT_LIMITS", "TASK", "TASK_NAMES", "TASK_DIM", "POINT_NAMES",
             "POINTS_SHAPE", "OPS", "WORKSPACE_SIZE")
ARRAYS = {"Q_LOWER": "float64", "Q_UPPER": "float64", "CONTINUOUS": "bool"}
TUPLES = ("JOINT_NAMES", "JOINT_TYPES", "TASK_NAMES", "POINT_NAMES", "POINTS_SHAPE")


def _stem(path):
    return os.path.splitext(os.path.basename(path))[0]


def twin_dir(path, header=None):
    """The cache folder of the compiled twin of the generated module at ``path`` (may not exist)."""
    if header is None:
        header = read_generated(path)[1]
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    key = hashlib.sha256(f"{TWIN_FORMAT}|{header.file_sha256}|{header.runtime_sha256}|{RUNTIME_SHA256}|{suffix}"
                         .encode()).hexdigest()[:16]
    return os.path.join(cache_dir(), "compiled", f"{_stem(path)}_{key}")


def extension_name(folder):
    """The module name of the twin's extension in ``folder``."""
    return "_ikgen_twin_" + os.path.basename(folder)


class CompiledModule:
    """A generated module's compiled twin, with the module's names: constants, the checked
    kernels (fk, jacobian, fk_jacobian, points, solve_into: arrays of the wrong dtype, layout or
    shape raise TypeError), and every other attribute from the generated module itself, imported
    (with numba) on first use, e.g. ``solve_batch_into``."""

    def __init__(self, path, folder, meta, extension):
        self.__file__ = os.path.abspath(path)  # the generated module this is the twin of
        self.__name__ = extension.__name__
        self._folder = folder
        self._jit = None
        for name in CONSTANTS:
            value = meta[name]
            setattr(self, name, tuple(value) if name in TUPLES else value)
        for name, dtype in ARRAYS.items():
            setattr(self, name, np.array(meta[name], dtype=dtype))
        n, m = self.DOF, self.TASK_DIM
        value = (4, 4) if self.TASK == "pose" else (m,)
        self._UNCHECKED = extension  # what Robot calls, with arrays it made itself
        self._CHECKS = (extension.all_finite, extension.poses_ok, extension.first_outside)
        self.fk = _checked(extension.fk, "fk", ((n,), value))
        self.jacobian = _checked(extension.jacobian, "jacobian", ((n,), (m, n)))
        self.fk_jacobian = _checked(extension.fk_jacobian, "fk_jacobian", ((n,), value, (m, n)))
        self.points = _checked(extension.points, "points", ((n,), self.POINTS_SHAPE))
        self.solve_into = _checked(extension.solve_into, "solve_into", (value, (n,), 1, 1, (n,), 1, 2),
                                   int_args=(3,))
        self.robot = Robot(self)

    def __repr__(self):
        return f"<ikgen compiled twin of {self.__file__!r} in {self._folder!r}>"

    def __getattr__(self, name):  # only for names the twin does not carry
        if name.startswith("__"):
            raise AttributeError(name)
        if self._jit is None:
            self._jit = import_generated(self.__file__)
        return getattr(self._jit, name)


def _checked(function, name, shapes, int_args=()):
    """function, called only with C-contiguous writeable arrays of float64 (int64 at the positions
    int_args). shapes: per argument, an exact shape (tuple) or a number of dimensions (int) whose
    sizes the function checks itself."""
    wanted = []
    for k, shape in enumerate(shapes):
        ndim = shape if isinstance(shape, int) else len(shape)
        exact = None if isinstance(shape, int) else shape
        wanted.append((np.dtype(np.int64 if k in int_args else np.float64), ndim, exact))

    def call(*args):
        if len(args) != len(wanted):
            raise TypeError(f"{name}: expected {len(wanted)} arrays, got {len(args)}")
        for k, (arg, (dtype, ndim, exact)) in enumerate(zip(args, wanted)):
            if not (type(arg) is np.ndarray and arg.dtype == dtype and arg.ndim == ndim and arg.flags.c_contiguous
                    and arg.flags.writeable and (exact is None or arg.shape == exact)):
                want = f"shape {exact}" if exact is not None else f"{ndim} dimension(s)"
                raise TypeError(f"{name}: argument {k + 1} must be a C-contiguous writeable {dtype} array of "
                                f"{want}, found {type(arg).__name__} {getattr(arg, 'dtype', '')} "
                                f"{getattr(arg, 'shape', '')}")
        return function(*args)

    call.__name__ = name
    call.__doc__ = f"{name} of the compiled twin (arguments as in the generated module, checked)."
    return call


def _compile_in_subprocess(path, stage):
    """``ikgen compile path`` in a child process: the compile imports numba, LLVM and setuptools,
    whose memory a program asking for a twin (to start without numba) should not carry for the
    rest of its life; the child exits and takes all that with it."""
    stage("compiling the twin in a child process (numba JIT, numba.pycc, gcc)")
    package_root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env = dict(os.environ)
    env["PYTHONPATH"] = package_root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    proc = subprocess.run([sys.executable, "-m", "ikgen", "compile", os.path.abspath(path), "--quiet"],
                          capture_output=True, text=True, env=env, check=False)
    if proc.returncode != 0:
        lines = (proc.stderr.strip() or proc.stdout.strip() or f"exit code {proc.returncode}").splitlines()
        raise IkgenError(lines[-1].removeprefix("ikgen: error: "))


def _valid_constant(name, value, meta) -> bool:
    """Whether ``value`` can be the constant ``name`` of a twin with meta ``meta`` (JSON types)."""
    def ints(v):
        return isinstance(v, list) and all(type(x) is int and x >= 0 for x in v)

    def strs(v):
        return isinstance(v, list) and all(isinstance(x, str) for x in v)

    if name in ("FORMAT_VERSION", "DOF", "TASK_DIM", "WORKSPACE_SIZE"):
        return type(value) is int and value >= 0
    if name == "HOLD_AT_LIMITS":
        return type(value) is bool
    if name == "TASK":
        return value in ("pose", "vector")
    if name == "POINTS_SHAPE":
        return ints(value) and len(value) == 2
    if name == "OPS":
        return isinstance(value, dict) and ints(list(value.values()))
    if name in ARRAYS:
        scalar = bool if ARRAYS[name] == "bool" else (int, float)
        return (isinstance(value, list) and len(value) == meta["DOF"]
                and all(isinstance(x, scalar) and (ARRAYS[name] == "bool" or type(x) is not bool) for x in value))
    if name in TUPLES:
        return strs(value)
    return isinstance(value, str)


def read_meta(meta_path, folder, path) -> dict:
    """The twin's meta.json, checked for every key and type the loader reads; IkgenError (one
    line, naming the fix) when it is truncated, not JSON or not what ``ikgen compile`` writes."""
    damaged = f"{folder}: the compiled twin's {META} is damaged ({{}}); delete the folder and run: ikgen compile {path}"
    try:
        with open(meta_path, "rb") as fh:
            meta = json.loads(fh.read(1 << 20).decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise IkgenError(damaged.format(f"not JSON: {str(exc).splitlines()[0][:80]}")) from None
    if not isinstance(meta, dict):
        raise IkgenError(damaged.format(f"a JSON {type(meta).__name__}, not an object"))
    if meta.get("twin_format") != TWIN_FORMAT or not isinstance(meta.get("file_sha256"), str):
        raise IkgenError(f"{folder}: does not belong to {path} (a damaged cache entry); delete the folder and "
                         f"run: ikgen compile {path}")
    for name in CONSTANTS + tuple(ARRAYS):
        if name not in meta:
            raise IkgenError(damaged.format(f"no {name}"))
        if not _valid_constant(name, meta[name], meta):  # DOF is checked before the arrays of its length
            raise IkgenError(damaged.format(f"{name} is {str(meta[name])[:40]!r}"))
    return meta


def load_twin(path, compile_missing=True, stage=None):
    """The :class:`CompiledModule` of the generated module at ``path``, compiling it first (in a
    child process) when it is not in the cache (``compile_missing``; else IkgenError)."""
    stage = stage or (lambda name: None)
    path = os.fspath(path)
    _, header = read_generated(path)
    folder = twin_dir(path, header)
    meta_path = os.path.join(folder, META)
    if not os.path.exists(meta_path):
        if not compile_missing:
            raise IkgenError(f"{path}: no compiled twin in {os.path.dirname(folder)}; run: ikgen compile {path}")
        _compile_in_subprocess(path, stage)
        if not os.path.exists(meta_path):
            raise IkgenError(f"{path}: ikgen compile ran but left no twin in {folder}")
    for trusted in (os.path.dirname(folder), folder, meta_path):
        check_private(trusted)  # the extension is loaded from here: nobody else may write it
    meta = read_meta(meta_path, folder, path)
    if meta["file_sha256"] != header.file_sha256:
        raise IkgenError(f"{folder}: does not belong to {path} (a damaged cache entry); delete the folder and "
                         f"run: ikgen compile {path}")  # checked before any of its code is loaded
    name = extension_name(folder)
    extension = sys.modules.get(name)
    if extension is None:
        so = os.path.join(folder, name + importlib.machinery.EXTENSION_SUFFIXES[0])
        spec = importlib.util.spec_from_file_location(name, so)
        if spec is None or not os.path.exists(so):
            raise IkgenError(f"{folder}: the compiled twin is incomplete (no {os.path.basename(so)}); "
                             f"delete the folder and run: ikgen compile {path}")
        check_private(so)
        extension = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(extension)
        sys.modules[name] = extension
    return CompiledModule(path, folder, meta, extension)
