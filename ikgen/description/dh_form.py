"""The DH YAML form: one row of Denavit-Hartenberg parameters per joint, optional base and tool."""
from __future__ import annotations

import math

from ikgen.description.rules import ANGLE_SLACK, MAX_CHAIN_JOINTS, MAX_LENGTH_M
from ikgen.description.spec import DHLink, RobotSpec
from ikgen.description.yaml_fields import (check_unique, read_joint, read_joint_list, read_name_and_description,
                                           read_parameters, read_transform)
from ikgen.errors import did_you_mean

DH_FIELDS = ("a", "alpha", "d", "theta")
CONVENTIONS = ("standard", "modified")
MAX_DH_ANGLE = 2 * math.pi   # radians; a DH alpha or theta beyond this is in degrees


def dh_form(doc, root) -> RobotSpec:
    """RobotSpec (form "dh", task "pose" or "position") from the top mapping of a DH file."""
    top = doc.mapping(root, "", required=("name", "convention", "joints"),
                      optional=("parameters", "description", "base", "tool", "task"))
    name, description = read_name_and_description(doc, top)
    convention = doc.string(top["convention"], "convention")
    if convention not in CONVENTIONS:
        raise doc.error("convention", f"'{convention}' is not supported{did_you_mean(convention, CONVENTIONS)}; "
                        f"expected one of: {', '.join(CONVENTIONS)}", top["convention"])
    task = "pose"
    if "task" in top:
        task = doc.string(top["task"], "task")
        if task not in ("pose", "position"):
            raise doc.error("task", f"'{task}' is not supported{did_you_mean(task, ('pose', 'position'))}; "
                            "expected one of: pose, position", top["task"])
    values = read_parameters(doc, top)
    names = set(values)
    joint_nodes = read_joint_list(doc, top["joints"])
    if len(joint_nodes) > MAX_CHAIN_JOINTS:
        raise doc.error("joints", f"{len(joint_nodes)} joints; a DH chain of at most {MAX_CHAIN_JOINTS} is supported "
                        "(the symbolic Jacobian of a longer one takes minutes to build)", top["joints"])
    joints, chain = [], []
    for i, node in enumerate(joint_nodes):
        field = f"joints[{i}]"
        joint, fields = read_joint(doc, node, field, values, extra=DH_FIELDS, require_limits=True)
        if joint.name in values:
            raise doc.error(f"{field}.name", f"'{joint.name}' is also a parameter name", node)
        dh = {k: doc.expression(fields[k], f"{field}.{k}", names, values) for k in DH_FIELDS}
        for k in DH_FIELDS:
            numeric = doc.number(fields[k], f"{field}.{k}", values)
            if k in ("a", "d") and abs(numeric) > MAX_LENGTH_M:
                raise doc.error(f"{field}.{k}", f"{'link length' if k == 'a' else 'offset'} {numeric:g} m is "
                                "implausible (more than 1 km)", fields[k])
            if k in ("alpha", "theta") and abs(numeric) > MAX_DH_ANGLE + ANGLE_SLACK:
                raise doc.error(f"{field}.{k}", f"angle {numeric:g} rad is beyond +-2*pi; DH angles are in "
                                "radians (write pi/2, not 90)", fields[k])
        joints.append(joint)
        chain.append(DHLink(joint=i, convention=convention, **dh))
    check_unique(doc, joints, joint_nodes, "joints")
    base = read_transform(doc, top["base"], "base", names, values) if "base" in top else None
    tool = read_transform(doc, top["tool"], "tool", names, values) if "tool" in top else None
    return RobotSpec(name=name, source=doc.source, form="dh", joints=tuple(joints), task=task,
                     parameters=tuple(values.items()), chain=tuple(chain), base=base, tool=tool,
                     description=description)
