"""The YAML form that refers to a URDF file and chooses the chain's base and tip links."""
from __future__ import annotations

import os

from ikgen.description.rules import robot_name_problem
from ikgen.description.spec import RobotSpec
from ikgen.description.urdf import load_urdf


def urdf_reference(doc, root, path) -> RobotSpec:
    """A YAML robot file that refers to a URDF: ``urdf: file`` (relative to the YAML file's folder),
    optional ``name``, ``base``, ``tip``, ``description``."""
    top = doc.mapping(root, "", required=("urdf",), optional=("name", "base", "tip", "description"))
    target = doc.string(top["urdf"], "urdf").strip()
    if not target:
        raise doc.error("urdf", "expected the path of a .urdf file", top["urdf"])
    urdf_path = target if os.path.isabs(target) else os.path.join(os.path.dirname(os.fspath(path)), target)
    if not os.path.exists(urdf_path):   # anything else that exists: read_text says what it is
        raise doc.error("urdf", f"no such file '{target}' (looked for {urdf_path}; the path is relative to "
                        "this YAML file's folder)", top["urdf"])
    if os.path.splitext(urdf_path)[1].lower() not in (".urdf", ".xml"):
        raise doc.error("urdf", f"'{target}' is not a .urdf file", top["urdf"])
    name = doc.identifier(top["name"], "name", robot_name_problem) if "name" in top else None
    base = doc.string(top["base"], "base").strip() if "base" in top else None
    tip = doc.string(top["tip"], "tip").strip() if "tip" in top else None
    description = doc.string(top["description"], "description") if "description" in top else None
    lines = {"": root.line, **{k: top[k].line for k in ("base", "tip") if k in top}}
    return load_urdf(urdf_path, base=base, tip=tip, name=name, description=description,
                     reference=(doc.source, lines))
