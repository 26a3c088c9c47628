"""The links and joints of a URDF, checked to form one tree, and the paths through it."""
from __future__ import annotations

from ikgen.description.safe_xml import Element, XmlDoc
from ikgen.errors import did_you_mean


def listing(names, limit=12):
    """'a, b, c' - at most ``limit`` names, so that the error stays one readable line."""
    names = list(names)
    if len(names) <= limit:
        return ", ".join(names)
    return ", ".join(names[:limit]) + f", ... ({len(names) - limit} more)"


class Tree:
    """Links and joints of a URDF, checked to form a single tree."""

    def __init__(self, u: XmlDoc, robot: Element):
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
            self._connect(name, element)
        self._find_root(robot)

    def _connect(self, name, element):
        u = self.u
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

    def _find_root(self, robot):
        u = self.u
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
            raise error(field, f"no link named '{name}'{did_you_mean(name, names)}; links: {listing(names)}")

    def path(self, base, tip, error):
        """Joint names from ``base`` down to ``tip``."""
        joints, link = [], tip
        while link != base:
            if link not in self.parent_joint:
                raise error("tip", f"link '{tip}' is not below the base link '{base}'; choose a tip "
                            f"among the leaves under it ({listing(self.leaves_below(base)) or 'none'}) "
                            "or another base", self.links[tip])
            joint = self.parent_joint[link]
            joints.append(joint)
            link = self.parent(joint)
        return joints[::-1]
