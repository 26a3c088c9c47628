"""The YAML entry point under its former name, for ``ikgen.api.read_spec`` until that calls
:func:`ikgen.description.read.read_spec`; delete this module then."""
from __future__ import annotations

from ikgen.description import read


def load_yaml_robot(path, urdf_loader=None):
    """:func:`ikgen.description.read.load_yaml_robot`; ``urdf_loader`` is ignored (the URDF
    reference form is always read)."""
    return read.load_yaml_robot(path)
