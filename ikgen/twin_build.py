"""Compiling a compiled twin (``ikgen compile``): a generated module's jitted kernels compiled
ahead of time by ``numba.pycc`` into a Python extension in the cache, which
``ikgen.runtime.twin`` loads without numba.

numba.pycc is upstream's pending-deprecation API: it is imported here only, with only its own
pending-deprecation notice silenced, and it needs setuptools (the ``compile`` extra).
"""
from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
import warnings

import numpy as np

from ikgen.errors import IkgenError
from ikgen.loading import import_generated, private_cache_dir, read_generated
from ikgen.runtime.twin import ARRAYS, CONSTANTS, META, TWIN_FORMAT, extension_name, twin_dir

INSTALL_HINT = "pip install 'ikgen[compile]'"
_PYCC_NOTICE = r"The 'pycc' module is pending deprecation"


def pycc():
    """numba.pycc.CC, imported with its pending-deprecation notice silenced (and no other warning);
    IkgenError naming the ``compile`` extra when numba.pycc or setuptools is missing."""
    try:
        from numba.core.errors import NumbaPendingDeprecationWarning

        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=_PYCC_NOTICE, category=NumbaPendingDeprecationWarning)
            from numba.pycc import CC
        import setuptools  # noqa: F401  (pycc drives the C compiler through it)
    except ImportError as exc:
        raise IkgenError(f"compiling a twin needs numba.pycc and setuptools ({exc}); install them: "
                         f"{INSTALL_HINT}") from None
    return CC


def _signatures(task):
    """pycc signatures of the exported kernels for a pose or vector task."""
    value = "f8[:,::1]" if task == "pose" else "f8[::1]"  # T (4, 4) or mu (m,)
    return {
        "solve_into": f"void({value}, f8[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:,::1])",
        "fk": f"void(f8[::1], {value})",
        "jacobian": "void(f8[::1], f8[:,::1])",
        "fk_jacobian": f"void(f8[::1], {value}, f8[:,::1])",
        "points": "void(f8[::1], f8[:,::1])",
        "all_finite": "b1(f8[::1])",
        "poses_ok": "b1(f8[:,:,::1])",
        "first_outside": "i8(f8[:,::1], f8[::1], f8[::1], b1[::1])",
        # the facade's entry points (generated modules have them; see Robot)
        "solve_at": f"i8({value}, f8[::1], f8[::1], i8, i8, i8, i8, i8)",
        "fk_if_finite": f"b1(f8[::1], {value})",
        "jacobian_if_finite": "b1(f8[::1], f8[:,::1])",
    }


def _exports(module):
    """Python functions for pycc to export, each calling one jitted function (compiled inline)."""
    from ikgen.runtime import lie

    solve, fk, jac, fkj, pts = module.solve_into, module.fk, module.jacobian, module.fk_jacobian, module.points
    finite, poses, outside = lie.all_finite, lie.poses_ok, lie.first_outside

    def solve_into(target, q0, params, iparams, q_out, ws, hist):
        solve(target, q0, params, iparams, q_out, ws, hist)

    def fk_(q, out):
        fk(q, out)

    def jacobian(q, out):
        jac(q, out)

    def fk_jacobian(q, out, J_out):
        fkj(q, out, J_out)

    def points(q, out):
        pts(q, out)

    def all_finite(values):
        return finite(values)

    def poses_ok(T):
        return poses(T)

    def first_outside(qs, lower, upper, continuous):
        return outside(qs, lower, upper, continuous)

    solve_at_, fk_if_finite_, jacobian_if_finite_ = module.solve_at, module.fk_if_finite, module.jacobian_if_finite

    def solve_at(target, q0, q_out, params_at, params_size, iparams_at, iparams_size, ws_at):
        return solve_at_(target, q0, q_out, params_at, params_size, iparams_at, iparams_size, ws_at)

    def fk_if_finite(q, out):
        return fk_if_finite_(q, out)

    def jacobian_if_finite(q, out):
        return jacobian_if_finite_(q, out)

    return {"solve_into": solve_into, "fk": fk_, "jacobian": jacobian, "fk_jacobian": fk_jacobian,
            "points": points, "all_finite": all_finite, "poses_ok": poses_ok, "first_outside": first_outside,
            "solve_at": solve_at, "fk_if_finite": fk_if_finite, "jacobian_if_finite": jacobian_if_finite}


def twin_meta(module, path, header):
    """The meta.json of the twin of ``module`` (the generated module at ``path``)."""
    meta = {"twin_format": TWIN_FORMAT, "file_sha256": header.file_sha256, "generated": os.path.abspath(path)}
    for name in CONSTANTS:
        value = getattr(module, name)
        meta[name] = list(value) if isinstance(value, tuple) else value
    for name in ARRAYS:
        meta[name] = np.asarray(getattr(module, name)).tolist()  # floats round-trip exactly through json
    return meta


def compile_twin(path, stage=None):
    """Compile the twin of the generated module at ``path`` into the cache when it is not there
    already -> (its folder, whether it was compiled now). Imports the module (numba JIT) and runs
    numba.pycc and the C compiler; the folder appears complete or not at all."""
    stage = stage or (lambda name: None)
    path = os.fspath(path)
    _, header = read_generated(path)
    folder = twin_dir(path, header)
    if os.path.exists(os.path.join(folder, META)):
        return folder, False
    CC = pycc()
    stage("importing the generated module (numba JIT)")
    module = import_generated(path)
    stage("compiling the extension (numba.pycc)")
    parent = private_cache_dir("compiled")  # twin_dir's parent, created private and checked
    work = tempfile.mkdtemp(prefix=".building-", dir=parent)
    os.chmod(work, 0o755)  # mkdtemp makes it private; the cache is readable like numba's
    try:
        try:
            cc = CC(extension_name(folder))  # checks for a C compiler
            cc.output_dir = work
            cc.verbose = False
            functions = _exports(module)
            for name, signature in _signatures(module.TASK).items():
                cc.export(name, signature)(functions[name])
            cc.compile()
        except Exception as exc:  # the C compiler or linker failed (numba's own errors pass through)
            detail = (str(exc).strip().splitlines() or [type(exc).__name__])[0][:160]
            raise IkgenError(f"{path}: compiling the twin failed ({detail}); it needs a C compiler (gcc) and the "
                             "Python headers (Debian: apt install gcc python3-dev)") from None
        with open(os.path.join(work, META), "w", encoding="utf-8") as fh:
            json.dump(twin_meta(module, path, header), fh, indent=1, sort_keys=True)
            fh.write("\n")
        for name in os.listdir(work):  # the compiler and linker write with the umask's mode
            file = os.path.join(work, name)
            os.chmod(file, os.stat(file).st_mode & ~0o022)
        try:
            os.rename(work, folder)
        except OSError:  # another process finished the same twin first: keep theirs
            if not os.path.exists(os.path.join(folder, META)):
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return folder, True


def timed_compile(path, stage=None):
    """(folder, seconds, compiled_now) for ``ikgen compile``."""
    t0 = time.perf_counter()
    folder, compiled_now = compile_twin(path, stage=stage)
    return folder, time.perf_counter() - t0, compiled_now
