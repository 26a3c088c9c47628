"""Shared fixtures. Robots load from the committed generated/ modules (what users import)."""
from __future__ import annotations

import numpy as np
import pytest

from tests.helpers import ROBOTS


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
