"""``ikgen.description.read.read_spec`` reads every robot file and every bad input exactly as
``ikgen.read_spec`` does: the same spec, or the same one-line message."""
from __future__ import annotations

import pytest

import ikgen
from ikgen.description import read
from ikgen.errors import DescriptionError
from tests.helpers import BAD_INPUTS, ROBOTS

FILES = sorted(BAD_INPUTS.glob("*.yaml")) + sorted(ROBOTS.glob("*.yaml"))


def _outcome(reader, path, **kw):
    try:
        spec = reader(path, **kw)
    except DescriptionError as exc:
        return "error", str(exc), exc.line
    return "spec", spec.canonical_json(), spec.source


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_same_outcome_as_the_library_entry(path):
    assert _outcome(read.read_spec, path) == _outcome(ikgen.read_spec, path)


@pytest.mark.parametrize("path, kw", [
    (ROBOTS / "urdf" / "ur5_robot.urdf", {"base": "base_link", "tip": "tool0"}),
    (ROBOTS / "urdf" / "ur5_robot.urdf", {}),
    (ROBOTS / "urdf" / "panda.urdf", {"tip": "no_such_link"}),
    (ROBOTS / "ur5.yaml", {"tip": "tool0"}),
    (ROBOTS / "ur5.txt", {}),
])
def test_suffix_dispatch_and_base_tip_like_the_library_entry(path, kw):
    assert _outcome(read.read_spec, path, **kw) == _outcome(ikgen.read_spec, path, **kw)
