"""Shared fixtures. Robots load from the committed generated/ modules (what users import)."""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = os.path.join(ROOT, "robots")
GENERATED = os.path.join(ROOT, "generated")

# A 2-link arm with link L1 to fill in (%s): the robot that cache tests rebuild with another length.
ARM_YAML = """name: arm
joints: [a, b]
parameters: {L1: %s, L2: 1.0}
fk:
  x: L1*cos(a) + L2*cos(a + b)
  y: L1*sin(a) + L2*sin(a + b)
"""


def run_cli(*args, cwd=ROOT, env=None, timeout=600):
    """Run `python -m ikgen ARGS` in a fresh process -> CompletedProcess (text)."""
    full_env = dict(os.environ)
    full_env["PYTHONPATH"] = ROOT + os.pathsep + full_env.get("PYTHONPATH", "")
    if env:
        full_env.update(env)
    return subprocess.run([sys.executable, "-m", "ikgen", *args], cwd=cwd, env=full_env, capture_output=True,
                          text=True, timeout=timeout)


@pytest.fixture(scope="session")
def planar2r():
    from generated import planar2r as module

    return module.robot


@pytest.fixture(scope="session")
def ur5():
    from generated import ur5 as module

    return module.robot


@pytest.fixture(scope="session")
def planar():
    """The lecture's arm through ikgen.load (the content-addressed cache), as an installed user
    without the generated/ package gets it."""
    import ikgen

    return ikgen.load(os.path.join(ROBOTS, "planar2r.yaml"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
