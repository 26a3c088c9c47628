"""Shared fixtures. Robots load from the committed generated/ modules (what users import)."""
from __future__ import annotations

import numpy as np
import pytest

from tests.helpers import ROBOTS

# The fast subset (-m "not slow") compiles one IK solver from a cold cache: the lecture's arm from
# generated/ (numba takes ~30 s a solver here). A test that asks for another robot's solver
# through one of these fixtures is slow; tests that compile one otherwise carry the marker.
SOLVER_FIXTURES = frozenset({"ur5", "planar", "ur5_urdf", "panda_urdf", "ur5_dh", "scaled_robots"})


def pytest_collection_modifyitems(config, items):
    for item in items:
        if SOLVER_FIXTURES.intersection(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)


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

    return ikgen.load(ROBOTS / "planar2r.yaml")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
