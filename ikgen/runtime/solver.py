"""The Robot facade's former home: generated modules import ``solver.Robot`` (see robot.py)."""
from ikgen.runtime.options import IKOptions  # noqa: F401
from ikgen.runtime.results import STATUS_NAMES, BatchResult, IKResult, PathResult  # noqa: F401
from ikgen.runtime.robot import Robot  # noqa: F401
