"""Read a robot YAML file (FK-expression form or DH form) into a RobotSpec.

YAML is composed into nodes and converted by hand so that every value keeps its line number
and duplicate keys are caught (PyYAML's loader silently keeps the last one). Only the safe
core schema is used: no tags that construct Python objects.
"""
from __future__ import annotations

import keyword
import math
import os
import re

import yaml

from ikgen.description import expr as expr_mod
from ikgen.description.spec import JOINT_TYPES, DHLink, Joint, RobotSpec, Transform
from ikgen.errors import DescriptionError, ExpressionError, did_you_mean

MAX_FILE_BYTES = 256_000  # a robot file is a few kB; refuse more before parsing (pure-Python YAML: ~10 s/MB)
MAX_VALUES = 20_000       # YAML values after expanding aliases (a "billion laughs" file expands to 10^9)
MAX_NAME = 64             # characters in a robot, joint, parameter or task-coordinate name
MAX_JOINTS = 64           # a serial arm; sympy's cost grows fast with the chain length
MAX_ENTRIES = 64          # fk task coordinates, points
MAX_LENGTH_M = 1e3        # |DH a|, |DH d|, base/tool offsets, prismatic limits: more than 1 km is a typo
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
#: Names the generated code uses itself; a joint or parameter may not shadow them.
RESERVED_NAMES = {"q", "math", "numba", "np", "pi", "out", "T_out", "J_out", "mu_out", "P_out"} | set(
    expr_mod.FUNCTIONS)
_RESERVED_PREFIXES = ("_x", "_q", "_t")


class Located:
    """A converted YAML value with the line it started on (1-based)."""

    __slots__ = ("value", "line")

    def __init__(self, value, line):
        self.value = value
        self.line = line


class Doc:
    """Helpers bound to one file for precise, one-line errors."""

    def __init__(self, source):
        self.source = source
        self.values_left = MAX_VALUES  # budget of converted YAML values (aliases count every time)

    def error(self, field, message, node=None):
        line = node.line if isinstance(node, Located) else node
        return DescriptionError(self.source, _one_line(field), _one_line(message), line)

    # -- structure ---------------------------------------------------------------------------
    def mapping(self, node, field, required=(), optional=()):
        if not isinstance(node.value, dict):
            raise self.error(field, f"expected a mapping, found {_kind(node.value)}", node)
        allowed = set(required) | set(optional)
        for key, (key_line, _) in node.value.items():
            if key not in allowed:
                raise self.error(_join(field, key), f"unknown key '{key}'{did_you_mean(key, sorted(allowed))}; "
                                 f"expected one of: {', '.join(sorted(allowed))}", key_line)
        for key in required:
            if key not in node.value:
                raise self.error(field, f"missing required key '{key}'", node)
        return {k: v for k, (_, v) in node.value.items()}

    def sequence(self, node, field, min_len=0, length=None):
        if not isinstance(node.value, list):
            raise self.error(field, f"expected a list, found {_kind(node.value)}", node)
        if length is not None and len(node.value) != length:
            raise self.error(field, f"expected a list of {length} entries, found {len(node.value)}", node)
        if len(node.value) < min_len:
            raise self.error(field, f"expected at least {min_len} entr{'y' if min_len == 1 else 'ies'}, "
                             f"found {len(node.value)}", node)
        return node.value

    def string(self, node, field):
        if not isinstance(node.value, str):
            raise self.error(field, f"expected a string, found {_kind(node.value)}", node)
        return node.value

    def identifier(self, node, field):
        name = self.string(node, field)
        if len(name) > MAX_NAME:
            raise self.error(field, f"name is {len(name)} characters long; at most {MAX_NAME} are allowed", node)
        if not _IDENT.match(name) or keyword.iskeyword(name):
            raise self.error(field, f"'{name}' is not a valid name; use letters, digits and _ "
                             "(not starting with a digit, not a Python keyword)", node)
        if name in RESERVED_NAMES or name.startswith(_RESERVED_PREFIXES):
            raise self.error(field, f"'{name}' is reserved for the generated code; choose another name", node)
        return name

    def number(self, node, field, values=None):
        """A finite float, from a number or a constant expression ('-pi/2')."""
        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise self.error(field, f"expected a number, found {_kind(value)}", node)
        if isinstance(value, float) and not math.isfinite(value):
            raise self.error(field, f"expected a finite number, found {value}", node)
        try:
            return expr_mod.evaluate(value, values)
        except ExpressionError as exc:
            raise self.error(field, str(exc), node) from None

    def expression(self, node, field, names, values=None):
        """A checked expression (kept as text or number) over ``names``; its constant parts
        (numbers, parameters from ``values``, pi) must have finite values."""
        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise self.error(field, f"expected a number or an expression, found {_kind(value)}", node)
        if isinstance(value, float) and not math.isfinite(value):
            raise self.error(field, f"expected a finite number, found {value}", node)
        try:
            expr_mod.parse_expression(value, names)
            expr_mod.check_constants(value, names, values or {})
        except ExpressionError as exc:
            raise self.error(field, str(exc), node) from None
        return value.strip() if isinstance(value, str) else value


def _join(field, key):
    if isinstance(key, int):
        return f"{field}[{key}]"
    return f"{field}.{key}" if field else str(key)


def _kind(value):
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean", type(None): "nothing (null)",
            int: "a number", float: "a number"}.get(type(value), type(value).__name__)


def _convert(node, doc, path="", depth=0, active=None):
    """YAML node -> Located tree; mappings become {key: (key_line, Located)}.

    ``active``: ids of the collection nodes being converted (an alias to one of them is a cycle)."""
    line = node.start_mark.line + 1
    active = set() if active is None else active
    doc.values_left -= 1
    if doc.values_left < 0:
        raise doc.error(path, f"file holds more than {MAX_VALUES} values once YAML aliases (*name) are "
                        "expanded; a robot file needs far fewer (write the values out, or use fewer aliases)", line)
    if depth > 50:
        raise doc.error(path, "nesting is too deep (more than 50 levels)", line)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in _COLLECTION_TAGS:
        # never constructed anyway (only node trees are read), but refused so nobody relies on it
        raise doc.error(path, f"YAML tag {_tag(node.tag)} is not allowed in a robot file", line)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        if id(node) in active:
            raise doc.error(path, "a YAML alias (*name) refers to a collection that contains it", line)
        active.add(id(node))
        try:
            return _convert_collection(node, doc, path, depth, active, line)
        finally:
            active.discard(id(node))
    if node.tag not in _SCALAR_TAGS:
        raise doc.error(path, f"YAML tag {_tag(node.tag)} is not allowed in a robot file", line)
    value = yaml.SafeLoader.construct_scalar(_SCALAR_LOADER, node)
    tag = node.tag
    try:
        if tag.endswith(":int"):
            value = _SCALAR_LOADER.construct_yaml_int(node)
        elif tag.endswith(":float"):
            value = _SCALAR_LOADER.construct_yaml_float(node)
        elif tag.endswith(":bool"):
            value = _SCALAR_LOADER.construct_yaml_bool(node)
        elif tag.endswith(":null"):
            value = None
    except ValueError:  # e.g. an integer of more than 4300 digits
        raise doc.error(path, f"cannot read the number {_clip(node.value)}", line) from None
    return Located(value, line)


def _convert_collection(node, doc, path, depth, active, line):
    if isinstance(node, yaml.SequenceNode):
        return Located([_convert(v, doc, _join(path, i), depth + 1, active) for i, v in enumerate(node.value)],
                       line)
    out = {}
    for key_node, value_node in node.value:
        key_line = key_node.start_mark.line + 1
        if not isinstance(key_node, yaml.ScalarNode):
            raise doc.error(path, "keys must be plain strings", key_line)
        if key_node.tag == "tag:yaml.org,2002:merge":
            raise doc.error(path, "YAML merge keys (<<) are not supported; write the keys out", key_line)
        if key_node.tag not in _SCALAR_TAGS:
            raise doc.error(path, f"YAML tag {_tag(key_node.tag)} is not allowed in a robot file", key_line)
        key = key_node.value
        if key in out:
            raise doc.error(_join(path, key), f"duplicate key '{key}' (first given on line {out[key][0]})", key_line)
        out[key] = (key_line, _convert(value_node, doc, _join(path, key), depth + 1, active))
    return Located(out, line)


def _one_line(text):
    """Escape newlines and other unprintable characters that a key or value from the file may
    carry into a message (a message is one line)."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)


def _tag(tag):
    return "!!" + tag[len("tag:yaml.org,2002:"):] if tag.startswith("tag:yaml.org,2002:") else tag


def _clip(text, limit=40):
    return repr(text if len(text) <= limit else text[:limit - 3] + "...")


# timestamp: a date such as 2024-01-31 is read as its text (a robot file has no dates to compute with)
_SCALAR_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "timestamp")}
_COLLECTION_TAGS = {"tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"}
_SCALAR_LOADER = yaml.SafeLoader("")


def read_text(path) -> tuple[str, str]:
    """(source name, text) with size and encoding checks."""
    source = os.path.relpath(path) if os.path.isabs(path) and not os.path.relpath(path).startswith("..") \
        else str(path)
    if not all(ch.isprintable() for ch in str(path)):
        # the path is printed into comments of the generated module: a newline there would
        # turn the rest of the file name into code
        raise DescriptionError(repr(str(path)), "", "file name contains a control character (newline, tab...); "
                               "rename the file")
    try:
        size = os.path.getsize(path)
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None
    if size > MAX_FILE_BYTES:
        raise DescriptionError(source, "", f"file is {size} bytes; robot files larger than "
                               f"{MAX_FILE_BYTES} bytes are refused (a robot file is a few kB)")
    try:
        with open(path, "rb") as fh:
            data = fh.read()
        return source, data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise DescriptionError(source, "", f"file is not UTF-8 text (byte 0x{data[exc.start]:02x} in column "
                               f"{column}); save it as UTF-8", line) from None
    except OSError as exc:
        raise DescriptionError(source, "", f"cannot read file: {exc.strerror}") from None


def parse_yaml_text(text, source):
    doc = Doc(source)
    try:
        nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        line = mark.line + 1 if mark else None
        context_mark = getattr(exc, "context_mark", None)
        context = getattr(exc, "context", None)
        if context and context_mark and mark and context_mark.line != mark.line:
            problem += f" ({context} started on line {context_mark.line + 1})"
        if "'\\t'" in problem:
            problem += "; indent with spaces, not tabs"
        if isinstance(exc, yaml.reader.ReaderError):  # a forbidden character: no mark, only its offset
            line = text.count("\n", 0, exc.position) + 1
            code = exc.character if isinstance(exc.character, int) else ord(exc.character)
            problem = f"control character U+{code:04X} is not allowed in YAML text"
        raise DescriptionError(source, "", f"malformed YAML: {problem}", line) from None
    except RecursionError:
        raise DescriptionError(source, "", "malformed YAML: nesting is too deep") from None
    if not nodes or nodes[0] is None:
        raise DescriptionError(source, "", "file is empty; expected a YAML mapping with name, joints and "
                               "fk (FK-expression form) or convention (DH form)")
    if len(nodes) > 1:
        raise DescriptionError(source, "", f"found {len(nodes)} YAML documents (separated by '---'); "
                               "a robot file holds exactly one", nodes[1].start_mark.line + 1)
    return doc, _convert(nodes[0], doc)


def load_yaml_robot(path, urdf_loader=None) -> RobotSpec:
    source, text = read_text(path)
    doc, root = parse_yaml_text(text, source)
    if not isinstance(root.value, dict):
        raise doc.error("", f"expected a mapping at the top level, found {_kind(root.value)}", root)
    keys = root.value.keys()
    if "fk" in keys:
        return _fk_form(doc, root)
    if "urdf" in keys:
        if urdf_loader is None:
            raise doc.error("urdf", "URDF references are not supported by this build of ikgen", root)
        return urdf_loader(doc, root, path)
    if "convention" in keys:
        return _dh_form(doc, root)
    raise doc.error("", "cannot tell the form of this robot file; expected the key 'fk' (FK-expression form), "
                    "'convention' (DH form) or 'urdf' (URDF reference)", root)


# -- shared pieces ------------------------------------------------------------------------------
def _name_and_description(doc, top):
    name = doc.identifier(top["name"], "name")
    if name.startswith("_"):
        # the module is written to <out>/<name>.py: '__init__' would replace the package's own file
        raise doc.error("name", f"'{name}' starts with '_'; a robot name must start with a letter", top["name"])
    description = doc.string(top["description"], "description") if "description" in top else ""
    return name, description


def _parameters(doc, top):
    values = {}
    if "parameters" not in top:
        return values
    node = top["parameters"]
    if not isinstance(node.value, dict):
        raise doc.error("parameters", f"expected a mapping of name: number, found {_kind(node.value)}", node)
    for key, (key_line, value) in node.value.items():
        field = f"parameters.{key}"
        doc.identifier(Located(key, key_line), field)
        values[key] = doc.number(value, field, values)
    return values


def _limits(doc, node, field, joint_type, values):
    items = doc.sequence(node, field, length=2)
    lower = doc.number(items[0], f"{field}[0]", values)
    upper = doc.number(items[1], f"{field}[1]", values)
    for i, value in enumerate((lower, upper)):
        if joint_type == "prismatic" and abs(value) > MAX_LENGTH_M:
            raise doc.error(f"{field}[{i}]", f"prismatic limit {value:g} m is implausible (more than 1 km); "
                            "limits are in metres", items[i])
        if joint_type != "prismatic" and abs(value) > 4 * math.pi + 1e-9:
            raise doc.error(f"{field}[{i}]", f"revolute limit {value:g} rad is beyond +-4*pi; limits are in "
                            "radians (write -pi/2, not -90)", items[i])
    if not lower < upper:
        raise doc.error(field, f"lower limit {lower:g} must be less than upper limit {upper:g}", node)
    if joint_type != "prismatic" and upper - lower > 4 * math.pi + 1e-9:
        raise doc.error(field, f"revolute range {upper - lower:g} rad is wider than 4*pi; "
                        "use type: continuous for a joint that turns without limit", node)
    return lower, upper


def _joint(doc, node, field, values, extra=(), require_limits=False):
    """A joint from a name string or a mapping; returns (Joint, fields dict)."""
    if isinstance(node.value, str):
        if require_limits:
            raise doc.error(field, "expected a mapping with name, type and the DH fields", node)
        name = doc.identifier(node, field)
        return Joint(name, "revolute", -math.pi, math.pi, True), {}
    fields = doc.mapping(node, field, required=("name",) + tuple(extra),
                         optional=("type", "limits"))
    name = doc.identifier(fields["name"], f"{field}.name")
    jtype = "revolute"
    if "type" in fields:
        jtype = doc.string(fields["type"], f"{field}.type")
        if jtype not in JOINT_TYPES:
            raise doc.error(f"{field}.type", f"'{jtype}' is not supported{did_you_mean(jtype, JOINT_TYPES)}; "
                            f"expected one of: {', '.join(JOINT_TYPES)}", fields["type"])
    if jtype == "continuous":
        if "limits" in fields:
            raise doc.error(f"{field}.limits", "a continuous joint has no limits; use type: revolute "
                            "to give limits", fields["limits"])
        return Joint(name, "revolute", -math.pi, math.pi, True), fields
    if "limits" in fields:
        lower, upper = _limits(doc, fields["limits"], f"{field}.limits", jtype, values)
        return Joint(name, jtype, lower, upper, False), fields
    if jtype == "prismatic":
        raise doc.error(f"{field}.limits", "a prismatic joint needs limits: [lower, upper] in metres", node)
    # a revolute joint without limits turns freely: it wraps like a continuous one
    return Joint(name, "revolute", -math.pi, math.pi, True), fields


def _joint_list(doc, node):
    items = doc.sequence(node, "joints", min_len=1)
    if len(items) > MAX_JOINTS:
        raise doc.error("joints", f"{len(items)} joints; at most {MAX_JOINTS} are supported", node)
    return items


def _check_unique(doc, joints, nodes, field):
    seen = {}
    for i, (joint, node) in enumerate(zip(joints, nodes)):
        if joint.name in seen:
            raise doc.error(f"{field}[{i}].name", f"duplicate joint name '{joint.name}' (also {field}[{seen[joint.name]}])",
                            node)
        seen[joint.name] = i


def _transform(doc, node, field, names, values=None):
    fields = doc.mapping(node, field, optional=("xyz", "rpy"))
    out = {}
    for key in ("xyz", "rpy"):
        if key in fields:
            items = doc.sequence(fields[key], f"{field}.{key}", length=3)
            out[key] = tuple(doc.expression(v, f"{field}.{key}[{i}]", names, values) for i, v in enumerate(items))
            for i, v in enumerate(items):
                numeric = doc.number(v, f"{field}.{key}[{i}]", values)
                if key == "xyz" and abs(numeric) > MAX_LENGTH_M:
                    raise doc.error(f"{field}.xyz[{i}]", f"offset {numeric:g} m is implausible (more than 1 km)", v)
    return Transform(**out)


# -- the two forms ----------------------------------------------------------------------------
def _fk_form(doc, root):
    top = doc.mapping(root, "", required=("name", "joints", "fk"), optional=("parameters", "description", "points"))
    name, description = _name_and_description(doc, top)
    values = _parameters(doc, top)
    joint_nodes = _joint_list(doc, top["joints"])
    joints = tuple(_joint(doc, n, f"joints[{i}]", values)[0] for i, n in enumerate(joint_nodes))
    _check_unique(doc, joints, joint_nodes, "joints")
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
    points = []
    if "points" in top:
        pnode = top["points"]
        if not isinstance(pnode.value, dict):
            raise doc.error("points", "expected a mapping of point name: [expression, ...]", pnode)
        if len(pnode.value) > MAX_ENTRIES:
            raise doc.error("points", f"{len(pnode.value)} points; at most {MAX_ENTRIES} are supported", pnode)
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
    return RobotSpec(name=name, source=doc.source, form="fk", joints=joints, task="vector",
                     parameters=tuple(values.items()), fk=tuple(fk), points=tuple(points),
                     description=description)


DH_FIELDS = ("a", "alpha", "d", "theta")
CONVENTIONS = ("standard", "modified")


def _dh_form(doc, root):
    top = doc.mapping(root, "", required=("name", "convention", "joints"),
                      optional=("parameters", "description", "base", "tool", "task"))
    name, description = _name_and_description(doc, top)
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
    values = _parameters(doc, top)
    names = set(values)
    joint_nodes = _joint_list(doc, top["joints"])
    joints, chain = [], []
    for i, node in enumerate(joint_nodes):
        field = f"joints[{i}]"
        joint, fields = _joint(doc, node, field, values, extra=DH_FIELDS, require_limits=True)
        if joint.name in values:
            raise doc.error(f"{field}.name", f"'{joint.name}' is also a parameter name", node)
        dh = {k: doc.expression(fields[k], f"{field}.{k}", names, values) for k in DH_FIELDS}
        for k in ("a", "alpha", "d", "theta"):
            numeric = doc.number(fields[k], f"{field}.{k}", values)
            if k in ("a", "d") and abs(numeric) > MAX_LENGTH_M:
                raise doc.error(f"{field}.{k}", f"{'link length' if k == 'a' else 'offset'} {numeric:g} m is "
                                "implausible (more than 1 km)", fields[k])
            if k in ("alpha", "theta") and abs(numeric) > 2 * math.pi + 1e-9:
                raise doc.error(f"{field}.{k}", f"angle {numeric:g} rad is beyond +-2*pi; DH angles are in "
                                "radians (write pi/2, not 90)", fields[k])
        joints.append(joint)
        chain.append(DHLink(joint=i, convention=convention, **dh))
    _check_unique(doc, joints, joint_nodes, "joints")
    base = _transform(doc, top["base"], "base", names, values) if "base" in top else None
    tool = _transform(doc, top["tool"], "tool", names, values) if "tool" in top else None
    return RobotSpec(name=name, source=doc.source, form="dh", joints=tuple(joints), task=task,
                     parameters=tuple(values.items()), chain=tuple(chain), base=base, tool=tool,
                     description=description)
