"""ikgen: inverse kinematics by code generation.

    robot = ikgen.load("robots/planar2r.yaml")
    result = robot.ik([1.0, 1.0], q0=[math.pi / 3, math.pi / 3], method="newton")

Public API: load, build, check, read_spec, Robot, IKOptions, IKResult, BatchResult, PathResult and
the errors. Imports are lazy so that a
control program importing a generated module (which imports ikgen.runtime) never pays for
sympy.
"""
from __future__ import annotations

__version__ = "0.1.0"

from ikgen.errors import (  # noqa: E402  (errors are cheap and always wanted)
    CodegenError,
    DescriptionError,
    IkgenError,
    SolverInputError,
    StaleGeneratedError,
)

__all__ = ["load", "build", "check", "read_spec", "Robot", "IKOptions", "IKResult", "BatchResult", "PathResult",
           "IkgenError", "DescriptionError",
           "SolverInputError", "StaleGeneratedError", "CodegenError", "__version__"]


def __getattr__(name):
    if name in ("load", "build", "check", "read_spec"):
        from ikgen import api

        return getattr(api, name)
    if name == "Robot":
        from ikgen.runtime.robot import Robot

        return Robot
    if name == "IKOptions":
        from ikgen.runtime.options import IKOptions

        return IKOptions
    if name in ("IKResult", "BatchResult", "PathResult"):
        from ikgen.runtime import results

        return getattr(results, name)
    raise AttributeError(f"module 'ikgen' has no attribute {name!r}")
