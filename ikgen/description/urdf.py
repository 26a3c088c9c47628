"""Read a URDF file (or a YAML file that refers to one) into a RobotSpec.

Only the kinematic chain from a base link to a tip link is used: each joint on it becomes an
:class:`~ikgen.description.spec.AxisLink` (its ``<origin>`` as a fixed transform, then motion
about/along its unit ``<axis>``; fixed joints keep only the origin). Everything else - meshes,
inertials, ``<gazebo>``/``<transmission>`` tags, side branches such as gripper fingers and
sensor frames - is ignored.

The XML is parsed with the standard library's expat, with every DTD refused before it is
read: a URDF has no use for one, and refusing it refuses entity expansion (billion laughs)
and external entities along with it. The file size is capped like every robot file.
"""
from __future__ import annotations

import keyword
import math
import os
import re
from xml.parsers import expat

from ikgen.description.spec import AxisLink, Joint, RobotSpec, Transform
from ikgen.description.yamlfile import RESERVED_NAMES, _RESERVED_PREFIXES, read_text
from ikgen.errors import DescriptionError, did_you_mean

JOINT_KINDS = ("revolute", "continuous", "prismatic", "fixed")
REFUSED_KINDS = {
    "floating": "a floating joint has 6 degrees of freedom (a free-flying base)",
    "planar": "a planar joint has 3 degrees of freedom",
}
MAX_LENGTH = 1e3          # metres; an origin or a prismatic limit beyond 1 km is a unit mistake
MAX_REVOLUTE_RANGE = 4 * math.pi
#: An origin angle this close to a multiple of pi/2 is taken as that multiple, exactly: URDFs
#: print pi/2 as 1.5707963267948966 or 1.57079632679, and the exact value gives exact zeros
#: (smaller kernels, no 6e-17 noise). 1e-11 rad moves a point 1 m away by 1e-11 m.
SNAP_ANGLE = 1e-11
_NUMBER = re.compile(r"^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")
_NONFINITE = re.compile(r"^[+-]?(?:nan|inf|infinity)$", re.IGNORECASE)


# -- XML ---------------------------------------------------------------------------------------
class Element:
    """A parsed XML element with the line it starts on."""

    __slots__ = ("tag", "attrib", "children", "line")

    def __init__(self, tag, attrib, line):
        self.tag = tag
        self.attrib = attrib
        self.children = []
        self.line = line

    def find(self, tag):
        for child in self.children:
            if child.tag == tag:
                return child
        return None

    def findall(self, tag):
        return [c for c in self.children if c.tag == tag]


class _Refused(Exception):
    def __init__(self, message, line):
        super().__init__(message)
        self.message = message
        self.line = line


def parse_xml(text, source) -> Element:
    """The root element of ``text``; DTDs (and so entities) are refused, errors carry a line."""
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack, roots = [], []

    def refuse_dtd(*_args):
        raise _Refused("a DOCTYPE (DTD) is not allowed in a URDF file; entity declarations could expand "
                       "without bound or read other files - remove the <!DOCTYPE ...> block",
                       parser.CurrentLineNumber)

    def refuse_entity(*_args):
        raise _Refused("entity declarations are not allowed in a URDF file; remove them",
                       parser.CurrentLineNumber)

    def external_entity(*_args):
        raise _Refused("external entities are not allowed in a URDF file; remove the reference",
                       parser.CurrentLineNumber)

    def start(tag, attrib):
        element = Element(tag, attrib, parser.CurrentLineNumber)
        if stack:
            stack[-1].children.append(element)
        else:
            roots.append(element)
        stack.append(element)

    def end(_tag):
        stack.pop()

    parser.StartDoctypeDeclHandler = refuse_dtd
    parser.EntityDeclHandler = refuse_entity
    parser.UnparsedEntityDeclHandler = refuse_entity
    parser.ExternalEntityRefHandler = external_entity
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(text, True)
    except _Refused as exc:
        raise DescriptionError(source, "", exc.message, exc.line) from None
    except expat.ExpatError as exc:
        reason = expat.errors.messages.get(exc.code, str(exc))
        raise DescriptionError(source, "", f"malformed XML: {reason}", exc.lineno) from None
    return roots[0]


# -- small readers -----------------------------------------------------------------------------
class _Urdf:
    """Error helpers bound to one URDF file."""

    def __init__(self, source):
        self.source = source

    def error(self, field, message, element=None):
        line = element.line if isinstance(element, Element) else element
        return DescriptionError(self.source, field, message, line)

    def number(self, text, field, element):
        text = text.strip()
        if _NONFINITE.match(text):
            raise self.error(field, f"expected a finite number, found '{text}'", element)
        if not _NUMBER.match(text):
            raise self.error(field, f"expected a number, found '{text}'", element)
        value = float(text)
        if not math.isfinite(value):
            raise self.error(field, f"expected a finite number, found '{text}' (too large)", element)
        return value

    def triple(self, element, attr, field, default):
        text = element.attrib.get(attr)
        if text is None:
            return default
        parts = text.split()
        if len(parts) != 3:
            raise self.error(f"{field} {attr}", f"expected 3 numbers separated by spaces, found '{text}'", element)
        return tuple(self.number(p, f"{field} {attr}", element) for p in parts)

    def attribute(self, element, attr, field):
        value = element.attrib.get(attr)
        if value is None or not value.strip():
            raise self.error(field, f"<{element.tag}> has no '{attr}' attribute", element)
        return value.strip()


def _listing(names, limit=12):
    """'a, b, c' - at most ``limit`` names, so that the error stays one readable line."""
    names = list(names)
    if len(names) <= limit:
        return ", ".join(names)
    return ", ".join(names[:limit]) + f", ... ({len(names) - limit} more)"


def sanitise_name(text) -> str:
    """A robot name usable as a Python identifier and module name."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text.strip())
    name = re.sub(r"_+", "_", name).strip("_") or "robot"
    if name[0].isdigit():
        name = "robot_" + name
    if keyword.iskeyword(name) or name in RESERVED_NAMES or name.startswith(_RESERVED_PREFIXES):
        name = name + "_robot"
    return name


# -- the model tree ----------------------------------------------------------------------------
class _Tree:
    """Links and joints of a URDF, checked to form a single tree."""

    def __init__(self, u: _Urdf, robot: Element):
        self.u = u
        self.links = {}        # name -> Element
        self.joints = {}       # name -> Element
        self.parent_joint = {}  # child link -> joint name
        self.child_joints = {}  # link -> [joint name]
        for element in robot.children:
            if element.tag.startswith("xacro:"):
                raise u.error("", f"<{element.tag}> is a xacro macro; this is an unexpanded xacro file - "
                              "expand it first (xacro robot.urdf.xacro > robot.urdf)", element)
            if element.tag == "link":
                name = u.attribute(element, "name", "link")
                if name in self.links:
                    raise u.error(f"link {name}", f"duplicate link name (first defined on line "
                                  f"{self.links[name].line})", element)
                self.links[name] = element
            elif element.tag == "joint":
                name = u.attribute(element, "name", "joint")
                if name in self.joints:
                    raise u.error(f"joint {name}", f"duplicate joint name (first defined on line "
                                  f"{self.joints[name].line})", element)
                self.joints[name] = element
        if not self.links:
            raise u.error("", "the robot has no <link> elements", robot)
        for name, element in self.joints.items():
            field = f"joint {name}"
            ends = {}
            for tag in ("parent", "child"):
                end = element.find(tag)
                if end is None:
                    raise u.error(field, f"missing <{tag} link=\"...\"/>", element)
                link = u.attribute(end, "link", f"{field} {tag}")
                if link not in self.links:
                    raise u.error(f"{field} {tag}", f"no link named '{link}'{did_you_mean(link, self.links)}; "
                                  "every joint's parent and child must be declared with <link name=...>", end)
                ends[tag] = link
            parent, child = ends["parent"], ends["child"]
            if parent == child:
                raise u.error(field, f"link '{parent}' is both parent and child", element)
            if child in self.parent_joint:
                other = self.parent_joint[child]
                raise u.error(field, f"link '{child}' already has parent joint '{other}' (line "
                              f"{self.joints[other].line}); a link with two parents closes a loop, and "
                              "ikgen handles trees only", element)
            self.parent_joint[child] = name
            self.child_joints.setdefault(parent, []).append(name)
        roots = [n for n in self.links if n not in self.parent_joint]
        if not roots:
            raise u.error("", "every link has a parent joint, so the joints form a closed loop; "
                          "a URDF is a tree with one root link", robot)
        if len(roots) > 1:
            listed = ", ".join(f"'{n}' (line {self.links[n].line})" for n in roots)
            raise u.error("", f"several root links (links that are no joint's child): {listed}; "
                          "a URDF must be one tree - connect them with joints", robot)
        self.root = roots[0]
        reached, todo = {self.root}, [self.root]
        while todo:
            for joint in self.child_joints.get(todo.pop(), ()):
                child = self.child(joint)
                reached.add(child)
                todo.append(child)
        unreached = [n for n in self.links if n not in reached]
        if unreached:
            raise u.error(f"link {unreached[0]}", f"not connected to the root link '{self.root}': its joints "
                          "form a closed loop", self.links[unreached[0]])

    def child(self, joint):
        return self.joints[joint].find("child").attrib["link"].strip()

    def parent(self, joint):
        return self.joints[joint].find("parent").attrib["link"].strip()

    def leaves_below(self, base):
        out, todo = [], [base]
        while todo:
            link = todo.pop()
            joints = self.child_joints.get(link, ())
            if not joints and link != base:
                out.append(link)
            todo.extend(self.child(j) for j in joints)
        return sorted(out, key=lambda n: self.links[n].line)

    def check_link(self, name, field, error):
        if name not in self.links:
            names = sorted(self.links, key=lambda n: self.links[n].line)
            raise error(field, f"no link named '{name}'{did_you_mean(name, names)}; links: {_listing(names)}")

    def path(self, base, tip, error):
        """Joint names from ``base`` down to ``tip``."""
        joints, link = [], tip
        while link != base:
            if link not in self.parent_joint:
                raise error("tip", f"link '{tip}' is not below the base link '{base}'; choose a tip "
                            f"among the leaves under it ({_listing(self.leaves_below(base)) or 'none'}) "
                            "or another base", self.links[tip])
            joint = self.parent_joint[link]
            joints.append(joint)
            link = self.parent(joint)
        return joints[::-1]


# -- joints ------------------------------------------------------------------------------------
def _origin(u, element, field):
    origin = element.find("origin")
    if origin is None:
        return Transform(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0))
    xyz = u.triple(origin, "xyz", f"{field} origin", (0.0, 0.0, 0.0))
    rpy = tuple(_snap(v) for v in u.triple(origin, "rpy", f"{field} origin", (0.0, 0.0, 0.0)))
    if max(abs(v) for v in xyz) > MAX_LENGTH:
        raise u.error(f"{field} origin xyz", f"offset {max(abs(v) for v in xyz):g} m is implausible "
                      "(more than 1 km); URDF lengths are in metres", origin)
    return Transform(xyz=xyz, rpy=rpy)


def _snap(angle):
    """A multiple of pi/2 as an exact expression (0, 'pi/2', '-pi', ...); other angles unchanged."""
    k = round(angle / (math.pi / 2))
    if abs(angle - k * math.pi / 2) > SNAP_ANGLE:
        return angle
    if k == 0:
        return 0
    if k % 2 == 0:
        return f"{k // 2}*pi" if abs(k) > 2 else ("pi" if k > 0 else "-pi")
    return f"{k}*pi/2" if abs(k) > 1 else ("pi/2" if k > 0 else "-pi/2")


def _axis(u, element, field):
    axis_el = element.find("axis")
    if axis_el is None:
        return (1.0, 0.0, 0.0)  # the URDF default
    axis = u.triple(axis_el, "xyz", f"{field} axis", None)
    if axis is None:
        raise u.error(f"{field} axis", "<axis> has no 'xyz' attribute", axis_el)
    norm = math.sqrt(sum(v * v for v in axis))
    if norm < 1e-9:
        raise u.error(f"{field} axis", f"axis {' '.join(f'{v:g}' for v in axis)} has zero length; "
                      "give the direction the joint moves about/along, e.g. xyz=\"0 0 1\"", axis_el)
    if abs(norm - 1.0) > 1e-12:
        axis = tuple(v / norm for v in axis)
    return tuple(float(v) + 0.0 for v in axis)


def _limits(u, element, field, kind):
    limit = element.find("limit")
    hint = ("add <limit lower=\"...\" upper=\"...\"/> (radians for revolute, metres for prismatic)"
            + (", or use type=\"continuous\" for a joint that turns without limit" if kind == "revolute" else ""))
    if limit is None:
        raise u.error(field, f"a {kind} joint needs joint limits: {hint}", element)
    values = []
    for attr in ("lower", "upper"):
        text = limit.attrib.get(attr)
        if text is None:
            raise u.error(f"{field} limit", f"<limit> has no '{attr}' attribute; {hint}", limit)
        values.append(u.number(text, f"{field} limit {attr}", limit))
    lower, upper = values
    if lower == upper == 0:
        raise u.error(f"{field} limit", "lower = upper = 0 leaves the joint no range (some exporters write this "
                      "for 'not set'); give the real limits" + (", use type=\"continuous\" for a joint that "
                      "turns without limit" if kind == "revolute" else "") + " or type=\"fixed\"", limit)
    if not lower < upper:
        raise u.error(f"{field} limit", f"lower limit {lower:g} must be less than upper limit {upper:g}"
                      + ("; use type=\"fixed\" for a joint that does not move" if lower == upper else ""), limit)
    if kind == "revolute" and upper - lower > MAX_REVOLUTE_RANGE + 1e-9:
        raise u.error(f"{field} limit", f"revolute range {upper - lower:g} rad is wider than 4*pi; use "
                      "type=\"continuous\" for a joint that turns without limit", limit)
    if kind == "prismatic" and max(abs(lower), abs(upper)) > MAX_LENGTH:
        raise u.error(f"{field} limit", f"prismatic limits [{lower:g}, {upper:g}] m are implausible "
                      "(more than 1 km)", limit)
    return lower, upper


def _chain(u, tree, joint_names):
    joints, chain = [], []
    for name in joint_names:
        element = tree.joints[name]
        field = f"joint {name}"
        kind = u.attribute(element, "type", field)
        if kind in REFUSED_KINDS:
            raise u.error(field, f"type '{kind}' is not supported: {REFUSED_KINDS[kind]}; ikgen solves serial "
                          "chains of revolute, continuous, prismatic and fixed joints - choose a base link "
                          "below this joint (--base)", element)
        if kind not in JOINT_KINDS:
            raise u.error(field, f"unknown joint type '{kind}'{did_you_mean(kind, JOINT_KINDS)}; expected one of: "
                          f"{', '.join(JOINT_KINDS)}", element)
        origin = _origin(u, element, field)
        if kind == "fixed":
            chain.append(AxisLink(joint=None, origin=origin, name=name))
            continue
        mimic = element.find("mimic")
        if mimic is not None:
            raise u.error(field, f"mimic joints are not supported on the chain (this joint copies "
                          f"'{mimic.attrib.get('joint', '?')}'); choose a tip link that does not pass through it",
                          mimic)
        axis = _axis(u, element, field)
        if kind == "continuous":
            joint = Joint(name, "revolute", -math.pi, math.pi, True)
        else:
            lower, upper = _limits(u, element, field, kind)
            joint = Joint(name, kind, lower, upper, False)
        chain.append(AxisLink(joint=len(joints), origin=origin, axis=axis, name=name))
        joints.append(joint)
    return tuple(joints), tuple(chain)


# -- entry points ------------------------------------------------------------------------------
def load_urdf(path, base=None, tip=None, name=None, description=None, _reference=None) -> RobotSpec:
    """RobotSpec for the chain ``base`` -> ``tip`` of a URDF file (task: the tip link's pose).

    base: default the root link; tip: default the only leaf below base. name: default the
    ``<robot name>`` made into an identifier. ``_reference``: (yaml source, {field: line}) when
    a YAML file chose base/tip, so that errors about them point there."""
    source, text = read_text(path)
    u = _Urdf(source)
    if _reference is None:
        hint = {"base": "--base LINK", "tip": "--tip LINK"}

        def error(field, message, element=None):
            return u.error(field, message, element)
    else:
        ref_source, ref_lines = _reference
        hint = {"base": f"'base: LINK' in {ref_source}", "tip": f"'tip: LINK' in {ref_source}"}

        def error(field, message, element=None):
            where = f"{message} (in {source}" + (f" line {element.line}" if isinstance(element, Element) else "") + ")"
            return DescriptionError(ref_source, field, where, ref_lines.get(field) or ref_lines.get(""))
    robot = parse_xml(text, source)
    if robot.tag != "robot":
        raise u.error("", f"expected a <robot> element at the top, found <{robot.tag}>", robot)
    tree = _Tree(u, robot)
    if base is None:
        base = tree.root
    else:
        tree.check_link(base, "base", error)
    if tip is None:
        leaves = tree.leaves_below(base)
        if not leaves:
            raise error("base", f"link '{base}' has no links below it; choose another base ({hint['base']})",
                        tree.links[base])
        if len(leaves) > 1:
            raise error("tip", f"the chain is ambiguous: {len(leaves)} leaf links below '{base}' "
                        f"({_listing(leaves)}); pass {hint['tip']} to choose the tool link (and "
                        f"{hint['base']} for another base than '{base}')")
        tip = leaves[0]
    else:
        tree.check_link(tip, "tip", error)
    if tip == base:
        raise error("tip", f"base and tip are the same link '{base}'; the chain needs at least one joint")
    joint_names = tree.path(base, tip, error)
    joints, chain = _chain(u, tree, joint_names)
    if not joints:
        raise error("tip", f"the chain '{base}' -> '{tip}' has only fixed joints ({', '.join(joint_names)}); "
                    "there is nothing to solve for")
    robot_name = robot.attrib.get("name", "").strip()
    if name is None:
        name = sanitise_name(robot_name or os.path.splitext(os.path.basename(path))[0])
    elif sanitise_name(name) != name:
        raise u.error("name", f"'{name}' is not a valid robot name; use letters, digits and _ (not starting "
                      f"with a digit, not a Python keyword or a name the generated code uses), e.g. "
                      f"'{sanitise_name(name)}'")
    if description is None:
        description = f"URDF robot '{robot_name}', chain {base} -> {tip}."
    return RobotSpec(name=name, source=source, form="urdf", joints=joints, task="pose", chain=chain,
                     description=description, base_link=base, tip_link=tip)


def yaml_urdf_reference(doc, root, path) -> RobotSpec:
    """A YAML robot file that refers to a URDF: ``urdf: file`` (relative to the YAML file's folder),
    optional ``name``, ``base``, ``tip``, ``description``."""
    top = doc.mapping(root, "", required=("urdf",), optional=("name", "base", "tip", "description"))
    target = doc.string(top["urdf"], "urdf").strip()
    if not target:
        raise doc.error("urdf", "expected the path of a .urdf file", top["urdf"])
    urdf_path = target if os.path.isabs(target) else os.path.join(os.path.dirname(os.fspath(path)), target)
    if not os.path.isfile(urdf_path):
        raise doc.error("urdf", f"no such file '{target}' (looked for {urdf_path}; the path is relative to "
                        "this YAML file's folder)", top["urdf"])
    if os.path.splitext(urdf_path)[1].lower() not in (".urdf", ".xml"):
        raise doc.error("urdf", f"'{target}' is not a .urdf file", top["urdf"])
    name = doc.identifier(top["name"], "name") if "name" in top else None
    base = doc.string(top["base"], "base").strip() if "base" in top else None
    tip = doc.string(top["tip"], "tip").strip() if "tip" in top else None
    description = doc.string(top["description"], "description") if "description" in top else None
    lines = {"": root.line, **{k: top[k].line for k in ("base", "tip") if k in top}}
    return load_urdf(urdf_path, base=base, tip=tip, name=name, description=description,
                     _reference=(doc.source, lines))
