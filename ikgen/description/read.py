"""Read any robot file into a RobotSpec: the form is chosen by the suffix, then (YAML) by the keys."""
from __future__ import annotations

import os

from ikgen.description.dh_form import dh_form
from ikgen.description.files import read_text
from ikgen.description.fk_form import fk_form
from ikgen.description.safe_yaml import kind, parse_yaml_text
from ikgen.description.spec import RobotSpec
from ikgen.description.urdf import load_urdf
from ikgen.description.urdf_ref import urdf_reference
from ikgen.description.yaml_fields import RobotDoc
from ikgen.errors import DescriptionError


def read_spec(path, base=None, tip=None) -> RobotSpec:
    """Parse a robot file (YAML: FK-expression or DH form, or a URDF reference; URDF) -> RobotSpec."""
    path = os.fspath(path)
    suffix = os.path.splitext(path)[1].lower()
    if suffix in (".urdf", ".xml"):
        return load_urdf(path, base=base, tip=tip)
    if suffix not in (".yaml", ".yml"):
        raise DescriptionError(path, "", f"unknown robot file type '{suffix or '(none)'}'; "
                               "expected .yaml, .yml or .urdf")
    if base is not None or tip is not None:
        raise DescriptionError(path, "", "--base/--tip apply to URDF files; a YAML file names them itself")
    return load_yaml_robot(path)


def load_yaml_robot(path) -> RobotSpec:
    """RobotSpec of a YAML robot file, whose keys tell its form: 'fk', 'convention' or 'urdf'."""
    source, text = read_text(path)
    doc, root = parse_yaml_text(text, source, RobotDoc)
    if not isinstance(root.value, dict):
        raise doc.error("", f"expected a mapping at the top level, found {kind(root.value)}", root)
    keys = root.value.keys()
    if "fk" in keys:
        return fk_form(doc, root)
    if "urdf" in keys:
        return urdf_reference(doc, root, path)
    if "convention" in keys:
        return dh_form(doc, root)
    raise doc.error("", "cannot tell the form of this robot file; expected the key 'fk' (FK-expression form), "
                    "'convention' (DH form) or 'urdf' (URDF reference)", root)
