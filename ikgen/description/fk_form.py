"""The FK-expression YAML form: joints, parameters and task coordinates written as expressions."""
from __future__ import annotations

from ikgen.description.rules import MAX_ENTRIES
from ikgen.description.safe_yaml import Located
from ikgen.description.spec import RobotSpec
from ikgen.description.yaml_fields import (check_unique, read_joint, read_joint_list, read_name_and_description,
                                           read_parameters)


def fk_form(doc, root) -> RobotSpec:
    """RobotSpec (form "fk", task "vector") from the top mapping of an FK-expression file."""
    top = doc.mapping(root, "", required=("name", "joints", "fk"), optional=("parameters", "description", "points"))
    name, description = read_name_and_description(doc, top)
    values = read_parameters(doc, top)
    joint_nodes = read_joint_list(doc, top["joints"])
    joints = tuple(read_joint(doc, n, f"joints[{i}]", values)[0] for i, n in enumerate(joint_nodes))
    check_unique(doc, joints, joint_nodes, "joints")
    for i, joint in enumerate(joints):
        if joint.name in values:
            raise doc.error(f"joints[{i}].name", f"'{joint.name}' is also a parameter name", joint_nodes[i])
    names = set(values) | {j.name for j in joints}
    fk_node = top["fk"]
    if not isinstance(fk_node.value, dict) or not fk_node.value:
        raise doc.error("fk", "expected a mapping of task coordinate: expression, with at least one entry", fk_node)
    if len(fk_node.value) > MAX_ENTRIES:
        raise doc.error("fk", f"{len(fk_node.value)} task coordinates; at most {MAX_ENTRIES} are supported", fk_node)
    fk = []
    for key, (key_line, value) in fk_node.value.items():
        field = f"fk.{key}"
        doc.identifier(Located(key, key_line), field)
        fk.append((key, doc.expression(value, field, names, values)))
    points = _points(doc, top, names, values) if "points" in top else []
    return RobotSpec(name=name, source=doc.source, form="fk", joints=joints, task="vector",
                     parameters=tuple(values.items()), fk=tuple(fk), points=tuple(points),
                     description=description)


def _points(doc, top, names, values):
    """[(name, (expr, ...)), ...] of the ``points`` to draw: 2 or 3 coordinates each, all alike."""
    pnode = top["points"]
    if not isinstance(pnode.value, dict):
        raise doc.error("points", "expected a mapping of point name: [expression, ...]", pnode)
    if len(pnode.value) > MAX_ENTRIES:
        raise doc.error("points", f"{len(pnode.value)} points; at most {MAX_ENTRIES} are supported", pnode)
    points = []
    for key, (key_line, value) in pnode.value.items():
        field = f"points.{key}"
        doc.identifier(Located(key, key_line), field)
        items = doc.sequence(value, field, min_len=2)
        if len(items) > 3:
            raise doc.error(field, f"expected 2 or 3 coordinates, found {len(items)}", value)
        points.append((key, tuple(doc.expression(v, f"{field}[{i}]", names, values)
                                  for i, v in enumerate(items))))
    dims = {len(p) for _, p in points}
    if len(dims) > 1:
        raise doc.error("points", "all points must have the same number of coordinates", pnode)
    return points
