"""URDF input: the generated FK of a URDF chain equals an independent numpy evaluation of the same
XML (parsed here with ElementTree), on the real UR5 and Panda files and on random chains; the
Jacobian equals central differences; the UR5 by URDF and by DH agree up to constant frames;
IK round trips reach the pose; every malformed or unsupported file is refused in one line."""
from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ikgen
from ikgen import cli
from ikgen.api import import_generated
from ikgen.description.urdf import load_urdf, sanitise_name
from ikgen.errors import DescriptionError
from ikgen.runtime.lie import rotation_error
from tests.helpers import ROOT

ROBOTS = os.path.join(ROOT, "robots")
UR5_URDF = os.path.join(ROBOTS, "urdf", "ur5_robot.urdf")
PANDA_URDF = os.path.join(ROBOTS, "urdf", "panda.urdf")


# -- an independent URDF chain evaluator (ElementTree + numpy) ---------------------------------------
def _rot(axis, angle):
    x, y, z = axis
    c, s, v = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return np.array([[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
                     [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
                     [z * x * v - y * s, z * y * v + x * s, c + z * z * v]])


def _origin(joint):
    T = np.eye(4)
    el = joint.find("origin")
    if el is not None:
        xyz = [float(v) for v in el.get("xyz", "0 0 0").split()]
        r, p, y = [float(v) for v in el.get("rpy", "0 0 0").split()]
        T[:3, :3] = _rot((0, 0, 1), y) @ _rot((0, 1, 0), p) @ _rot((1, 0, 0), r)
        T[:3, 3] = xyz
    return T


class ReferenceChain:
    """base -> tip of a URDF file: FK as a product of origin transforms and joint motions."""

    def __init__(self, path, base, tip):
        root = ET.parse(path).getroot()
        by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
        chain, link = [], tip
        while link != base:
            joint = by_child[link]
            chain.append(joint)
            link = joint.find("parent").get("link")
        self.steps = []
        for joint in reversed(chain):
            kind = joint.get("type")
            axis_el = joint.find("axis")
            axis = np.array([float(v) for v in axis_el.get("xyz").split()]) if axis_el is not None \
                else np.array([1.0, 0.0, 0.0])
            if kind != "fixed":
                axis = axis / np.linalg.norm(axis)
            self.steps.append((joint.get("name"), kind, _origin(joint), axis))
        self.joint_names = tuple(name for name, kind, _, _ in self.steps if kind != "fixed")

    def fk(self, q):
        T, i = np.eye(4), 0
        for _, kind, origin, axis in self.steps:
            T = T @ origin
            if kind == "fixed":
                continue
            M = np.eye(4)
            if kind == "prismatic":
                M[:3, 3] = axis * q[i]
            else:
                M[:3, :3] = _rot(axis, q[i])
            T = T @ M
            i += 1
        return T


def _vee_rate(R_plus, R_minus, R, h):
    """Angular velocity (base frame) from a central difference of R(q)."""
    W = (R_plus - R_minus) / (2 * h) @ R.T
    return np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2


def fd_jacobian(fk, q, h=1e-6):
    T = fk(q)
    J = np.zeros((6, len(q)))
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        Tp, Tm = fk(q + dq), fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        J[3:, i] = _vee_rate(Tp[:3, :3], Tm[:3, :3], T[:3, :3], h)
    return J


# -- fixtures ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def ur5_urdf():
    return import_generated(os.path.join(ROOT, "generated", "ur5_urdf.py")).robot


@pytest.fixture(scope="module")
def panda_urdf():
    return import_generated(os.path.join(ROOT, "generated", "panda_urdf.py")).robot


@pytest.fixture(scope="module")
def ur5_dh():
    return import_generated(os.path.join(ROOT, "generated", "ur5.py")).robot


REAL = [("ur5_urdf", UR5_URDF, "base_link", "tool0"), ("panda_urdf", PANDA_URDF, "panda_link0", "panda_link8")]


@pytest.mark.parametrize("name, path, base, tip", REAL)
def test_real_urdf_fk_and_jacobian_match_numpy_reference(name, path, base, tip, request):
    robot = request.getfixturevalue(name)
    ref = ReferenceChain(path, base, tip)
    assert robot.joint_names == ref.joint_names
    rng = np.random.default_rng(3)
    for _ in range(25):
        q = robot.random_q(rng)
        # 1e-10, not 1e-13: the loader takes the UR file's 1.57079632679 as exactly pi/2 (5e-12 rad off)
        assert np.allclose(robot.fk(q), ref.fk(q), atol=1e-10)
    for _ in range(5):
        q = robot.random_q(rng)
        assert np.allclose(robot.jacobian(q), fd_jacobian(ref.fk, q), atol=1e-7)
        assert np.allclose(robot.jacobian(q), fd_jacobian(robot.fk, q), atol=1e-7)


@pytest.mark.parametrize("name, path, base, tip", REAL)
def test_committed_copies_keep_the_published_limits(name, path, base, tip, request):
    robot = request.getfixturevalue(name)
    root = ET.parse(path).getroot()
    limits = {j.get("name"): j.find("limit") for j in root.findall("joint")}
    for joint, lo, hi in zip(robot.joint_names, robot.lower, robot.upper):
        assert (lo, hi) == (float(limits[joint].get("lower")), float(limits[joint].get("upper")))


def _published(relative):
    """A file of the installed example-robot-data package (the 'bench' extra), or None."""
    import importlib.metadata

    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    path = dist.locate_file(f"cmeel.prefix/share/example-robot-data/robots/{relative}")
    return str(path) if os.path.isfile(path) else None


@pytest.mark.parametrize("relative, copy, base, tip", [
    ("ur_description/urdf/ur5_robot.urdf", UR5_URDF, "base_link", "tool0"),
    ("panda_description/urdf/panda.urdf", PANDA_URDF, "panda_link0", "panda_link8"),
])
def test_committed_copy_has_the_published_chain(relative, copy, base, tip):
    published = _published(relative)
    if published is None:
        pytest.skip("example-robot-data is not installed (pip install .[bench])")
    a, b = load_urdf(published, base=base, tip=tip), load_urdf(copy, base=base, tip=tip)
    assert (a.joints, a.chain, a.name) == (b.joints, b.chain, b.name)
    with pytest.raises(DescriptionError, match="ambiguous"):  # the full trees need --tip as well
        load_urdf(published)


def test_urdf_and_dh_ur5_agree_up_to_constant_frames(ur5_urdf, ur5_dh):
    # B: the URDF's own "base_link to UR 'Base' coordinates" fixed joint (a 180 deg turn about z).
    # The DH table of robots/ur5.yaml is written in UR's Base frame, so T_urdf = B T_dh E.
    B = ReferenceChain(UR5_URDF, "base_link", "base").fk([])
    assert np.allclose(B, np.diag([-1.0, -1.0, 1.0, 1.0]), atol=1e-11)
    zero = np.zeros(6)
    E = np.linalg.inv(B @ ur5_dh.fk(zero)) @ ur5_urdf.fk(zero)
    # tool0 is "the frame coincident with the all-zeros TCP on the UR controller": DH frame 6
    # itself; the URDF's rounded pi/2 constants (1.57079632679) leave ~1e-11 of difference.
    assert np.allclose(E, np.eye(4), atol=1e-9)
    rng = np.random.default_rng(11)
    for _ in range(30):
        q = ur5_urdf.random_q(rng)
        assert np.allclose(ur5_urdf.fk(q), B @ ur5_dh.fk(q) @ E, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5_urdf", "panda_urdf"])
def test_ik_round_trip_reaches_the_pose(name, request):
    robot = request.getfixturevalue(name)
    rng = np.random.default_rng(2024)
    reached = 0
    for _ in range(20):
        target = robot.fk(robot.random_q(rng))
        result = robot.ik(target, q0=robot.random_q(rng))
        F = robot.fk(result.q)
        position_error = np.linalg.norm(F[:3, 3] - target[:3, 3])
        rotation = rotation_error(F[:3, :3], target[:3, :3])
        ok = position_error < 1e-9 and rotation < 1e-9 and robot.within_limits(result.q)
        reached += ok
        if result.converged:  # the flag must never claim more than the FK shows
            assert ok
    assert reached >= 19  # 200 problems: UR5 200/200, Panda 199/200 at the time of writing


# -- random chains through the whole pipeline ---------------------------------------------------------
def _fmt(values):
    return " ".join(repr(float(v)) for v in values)


@st.composite
def random_chains(draw):
    n = draw(st.integers(1, 7))
    coord = st.floats(-1.0, 1.0, allow_nan=False)
    # real URDFs mostly turn frames by multiples of pi/2 (snapped to exact values by the loader)
    angle = st.one_of(st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi, 1.57079632679]),
                      st.floats(-math.pi, math.pi, allow_nan=False))
    joints = []
    for i in range(n):
        kind = draw(st.sampled_from(["revolute", "continuous", "prismatic", "fixed"]))
        if i == n - 1 and all(k == "fixed" for k, *_ in joints) and kind == "fixed":
            kind = "revolute"  # at least one joint moves
        xyz = [draw(coord) for _ in range(3)]
        rpy = [draw(angle) for _ in range(3)]
        axis = draw(st.lists(st.floats(-2.0, 2.0, allow_nan=False), min_size=3, max_size=3)
                    .filter(lambda a: np.linalg.norm(a) > 0.1))
        span = 0.5 if kind == "prismatic" else 3.0
        lower = draw(st.floats(-span, -0.01))
        upper = draw(st.floats(0.01, span))
        joints.append((kind, xyz, rpy, axis, lower, upper))
    branch = draw(st.booleans())  # a sensor frame off the chain: then the tip must be named
    return joints, branch, draw(st.integers(0, 2**32 - 1))


def _chain_urdf(joints, branch):
    lines = ['<?xml version="1.0"?>', '<robot name="random-arm">', '  <link name="l0"/>']
    for i, (kind, xyz, rpy, axis, lower, upper) in enumerate(joints):
        lines.append(f'  <link name="l{i + 1}"><inertial><mass value="1"/></inertial></link>')
        lines.append(f'  <joint name="j{i}" type="{kind}"><parent link="l{i}"/><child link="l{i + 1}"/>')
        lines.append(f'    <origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/>')
        if kind != "fixed":
            lines.append(f'    <axis xyz="{_fmt(axis)}"/>')
        if kind in ("revolute", "prismatic"):
            lines.append(f'    <limit lower="{lower!r}" upper="{upper!r}" effort="1" velocity="1"/>')
        lines.append("  </joint>")
    if branch:
        lines.append('  <link name="camera"/><joint name="camera_mount" type="fixed"><parent link="l0"/>'
                     '<child link="camera"/><origin xyz="0 0 0.5"/></joint>')
    lines.append("</robot>")
    return "\n".join(lines)


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
@given(random_chains())
def test_random_urdf_chains_build_to_fk_equal_to_numpy_reference(case):
    joints, branch, seed = case
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "arm.urdf")
        with open(path, "w") as fh:
            fh.write(_chain_urdf(joints, branch))
        tip = f"l{len(joints)}"
        [result] = ikgen.build([path], out_dir=os.path.join(tmp, "generated"), tip=tip if branch else None)
        assert os.path.basename(result.output) == "random_arm.py"
        robot = import_generated(result.output).robot
        ref = ReferenceChain(path, "l0", tip)
        assert robot.joint_names == ref.joint_names
        rng = np.random.default_rng(seed)
        for _ in range(3):
            q = robot.random_q(rng)
            assert np.allclose(robot.fk(q), ref.fk(q), atol=1e-10)


# -- entry points: CLI, load, YAML reference, check ----------------------------------------------------
ARM = """<?xml version="1.0"?>
<robot name="two-link arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="lower"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  {extra}
</robot>
"""


def _write(folder, name, text):
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
    return path


def test_spec_of_a_small_urdf(tmp_path):
    spec = load_urdf(_write(tmp_path, "arm.urdf", ARM.format(extra="")))
    assert (spec.name, spec.form, spec.task, spec.base_link, spec.tip_link) == \
        ("two_link_arm", "urdf", "pose", "base", "lower")
    shoulder, elbow = spec.joints
    assert (shoulder.type, shoulder.lower, shoulder.upper, shoulder.continuous) == ("revolute", -2.0, 2.0, False)
    assert (elbow.type, elbow.lower, elbow.upper, elbow.continuous) == ("revolute", -math.pi, math.pi, True)
    assert spec.chain[0].axis == (0.0, 0.0, 1.0)  # "0 0 2" normalised
    assert spec.chain[1].origin.xyz == (0.5, 0.0, 0.0)


def test_angles_near_multiples_of_half_pi_are_exact_others_kept():
    spec = load_urdf(UR5_URDF, base="base_link", tip="tool0")
    assert spec.chain[1].origin.rpy == (0, "pi/2", 0)        # 1.57079632679 in the file
    assert spec.chain[-1].origin.rpy == ("-pi/2", 0, 0)      # tool0's fixed joint
    assert spec.chain[-1].joint is None and spec.chain[-1].name == "wrist_3_link-tool0_fixed_joint"
    hand = load_urdf(PANDA_URDF, tip="panda_hand")
    assert hand.chain[-1].origin.rpy == (0, 0, -0.7853981633974483)


def test_cli_build_with_base_and_tip_and_load(tmp_path, capsys):
    sensor = ('<link name="tool"/><joint name="flange" type="fixed"><parent link="lower"/><child link="tool"/>'
              '<origin xyz="0.3 0 0"/></joint><link name="cam"/><joint name="cam_mount" type="fixed">'
              '<parent link="upper"/><child link="cam"/></joint>')
    path = _write(tmp_path, "arm.urdf", ARM.format(extra=sensor))
    out = tmp_path / "generated"
    assert cli.main(["build", path, "--out", str(out), "--base", "base", "--tip", "tool", "--quiet"]) == 0
    robot = import_generated(out / "two_link_arm.py").robot
    ref = ReferenceChain(path, "base", "tool")
    q = np.array([0.3, -1.2])
    assert np.allclose(robot.fk(q), ref.fk(q), atol=1e-12)
    loaded = ikgen.load(path, base="upper", tip="tool")
    assert loaded.joint_names == ("elbow",)
    assert np.allclose(loaded.fk([0.4]), ReferenceChain(path, "upper", "tool").fk([0.4]), atol=1e-12)


def test_yaml_reference_and_check(tmp_path):
    robots = tmp_path / "robots"
    (robots / "urdf").mkdir(parents=True)
    extra = '<link name="cam"/><joint name="cam_mount" type="fixed"><parent link="upper"/><child link="cam"/></joint>'
    urdf = _write(robots / "urdf", "arm.urdf", ARM.format(extra=extra))
    _write(robots, "arm.yaml", "urdf: urdf/arm.urdf\nname: my_arm\nbase: base\ntip: lower\n"
           "description: the test arm\n")
    _write(robots, "plain.urdf", ARM.format(extra=""))  # unambiguous, so ikgen check can read it bare
    out = tmp_path / "generated"
    results = ikgen.build(sorted(str(p) for p in robots.glob("*.*")), out_dir=str(out))
    assert sorted(os.path.basename(r.output) for r in results) == ["my_arm.py", "two_link_arm.py"]
    spec = ikgen.read_spec(robots / "arm.yaml")
    assert (spec.name, spec.description, spec.tip_link) == ("my_arm", "the test arm", "lower")
    assert ikgen.check(out_dir=str(out), robots_dir=str(robots)) == []
    with open(urdf, "a") as fh:  # editing the referenced URDF makes the YAML's module stale
        fh.write("\n")
    assert ikgen.check(out_dir=str(out), robots_dir=str(robots)) == []  # whitespace: same robot
    _write(robots / "urdf", "arm.urdf", ARM.format(extra=extra).replace('xyz="0.5 0 0"', 'xyz="0.6 0 0"'))
    [problem] = ikgen.check(out_dir=str(out), robots_dir=str(robots))
    assert "my_arm.py" in problem and "stale" in problem


@pytest.mark.parametrize("yaml_text, expected", [
    ("urdf: nowhere.urdf\n", "no such file 'nowhere.urdf'"),
    ("urdf: arm.urdf\ntip: elbo\n", "arm.yaml:2: tip: no link named 'elbo'"),
    ("urdf: arm.urdf\nbase: lower\n", "arm.yaml:2: base: link 'lower' has no links below it"),
    ("urdf: arm.urdf\nname: 9lives\n", "arm.yaml:2: name: '9lives' is not a valid name"),
    ("urdf: arm.urdf\nbsae: base\n", "unknown key 'bsae' (did you mean 'base'?)"),
])
def test_yaml_reference_errors_point_at_the_yaml(tmp_path, yaml_text, expected):
    _write(tmp_path, "arm.urdf", ARM.format(extra=""))
    path = _write(tmp_path, "arm.yaml", yaml_text)
    with pytest.raises(DescriptionError) as info:
        ikgen.read_spec(path)
    assert expected in str(info.value)


def test_ambiguous_chain_from_yaml_says_to_set_tip(tmp_path):
    extra = '<link name="cam"/><joint name="cam_mount" type="fixed"><parent link="upper"/><child link="cam"/></joint>'
    _write(tmp_path, "arm.urdf", ARM.format(extra=extra))
    path = _write(tmp_path, "arm.yaml", "urdf: arm.urdf\n")
    with pytest.raises(DescriptionError, match=r"arm.yaml:1: tip: .*\(lower, cam\).*'tip: LINK' in"):
        ikgen.read_spec(path)


# -- refusals -------------------------------------------------------------------------------------------
def _joint(name, parent, child, kind="revolute", body='<limit lower="-1" upper="1"/>'):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'{body}</joint>')


def _robot(*parts, links=("a", "b", "c")):
    return ('<?xml version="1.0"?>\n<robot name="bad">\n' + "".join(f'<link name="{n}"/>\n' for n in links)
            + "\n".join(parts) + "\n</robot>\n")


LIMIT = '<limit lower="-1" upper="1"/>'
GOOD_AB = _joint("j1", "a", "b")
GOOD_BC = _joint("j2", "b", "c")
LAUGHS = ('<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
          + "".join(f' <!ENTITY lol{i} "{("&lol" + (str(i - 1) if i > 1 else "") + ";") * 10}">\n'
                    for i in range(1, 10))
          + ']>\n<robot name="&lol9;"><link name="a"/></robot>\n')
EXTERNAL = ('<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
            '<robot name="x"><link name="&x;"/></robot>\n')

REFUSALS = [
    # (id, urdf text, build args, expected message fragments)
    ("malformed", '<robot name="x">\n<link name="a">\n</robot>\n', [], ["bad.urdf:3", "malformed XML: mismatched tag"]),
    ("not-robot", '<model name="x"/>\n', [], ["expected a <robot> element"]),
    ("billion-laughs", LAUGHS, [], ["bad.urdf:2", "DOCTYPE", "not allowed"]),
    ("external-entity", EXTERNAL, [], ["DOCTYPE", "not allowed"]),
    ("xacro", '<robot name="x" xmlns:xacro="http://ros.org/wiki/xacro">\n<xacro:macro name="m"/>\n</robot>',
     [], ["bad.urdf:2", "xacro", "expand it first"]),
    ("missing-link", _robot(GOOD_AB, _joint("j2", "b", "d")), [], ["joint j2 child", "no link named 'd'"]),
    ("missing-parent", _robot(GOOD_AB, '<joint name="j2" type="fixed"><child link="c"/></joint>'), [],
     ["joint j2", "missing <parent"]),
    ("duplicate-link", _robot(GOOD_AB, links=("a", "b", "a")), [], ["duplicate link name", "line 3"]),
    ("several-roots", _robot(GOOD_AB), [], ["several root links", "'a'", "'c'"]),
    ("two-parents", _robot(GOOD_AB, GOOD_BC, _joint("j3", "a", "c")), [], ["joint j3", "already has parent joint 'j2'",
                                                                           "loop"]),
    ("loop", _robot(GOOD_AB, _joint("j2", "b", "c"), _joint("j3", "c", "b"), links=("a", "b", "c")), [],
     ["already has parent"]),
    ("detached-loop", _robot(_joint("j2", "b", "c"), _joint("j3", "c", "b")), [], ["not connected to the root",
                                                                                    "closed loop"]),
    ("tip-not-below", _robot(GOOD_AB, GOOD_BC), ["--base", "b", "--tip", "a"], ["tip", "'a' is not below the base "
                                                                               "link 'b'", "c"]),
    ("ambiguous", _robot(GOOD_AB, _joint("j2", "a", "c")), [], ["ambiguous", "(b, c)", "--tip LINK", "--base LINK"]),
    ("unknown-tip", _robot(GOOD_AB, GOOD_BC), ["--tip", "cc"], ["no link named 'cc' (did you mean 'c'?)"]),
    ("same-base-tip", _robot(GOOD_AB, GOOD_BC), ["--base", "b", "--tip", "b"], ["same link 'b'"]),
    ("only-fixed", _robot(_joint("j1", "a", "b", "fixed", ""), GOOD_BC), ["--tip", "b"], ["only fixed joints"]),
    ("revolute-no-limit", _robot(GOOD_AB, _joint("j2", "b", "c", body="")), [],
     ["joint j2", "needs joint limits", "lower=", "upper=", 'type="continuous"']),
    ("prismatic-no-limit", _robot(GOOD_AB, _joint("j2", "b", "c", "prismatic", "")), [],
     ["a prismatic joint needs joint limits", "metres"]),
    ("limit-no-upper", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="0"/>')), [],
     ["<limit> has no 'upper'"]),
    ("lower-above-upper", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="1" upper="-1"/>')), [],
     ["joint j2 limit", "lower limit 1 must be less than upper limit -1"]),
    ("zero-range", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="0" upper="0"/>')), [],
     ["lower = upper = 0", "no range", 'type="continuous"', 'type="fixed"']),
    ("many-leaves", _robot(*[_joint(f"j{i}", "a", f"s{i}", "fixed", "") for i in range(15)],
                           links=["a"] + [f"s{i}" for i in range(15)]), [], ["15 leaf links", "s11, ... (3 more)"]),
    ("too-wide", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="-10" upper="10"/>')), [],
     ["wider than 4*pi", "continuous"]),
    ("nan-origin", _robot(GOOD_AB, _joint("j2", "b", "c", body='<origin xyz="0 nan 0"/><limit lower="-1" upper="1"/>')),
     [], ["joint j2 origin xyz", "finite number", "nan"]),
    ("inf-limit", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="-1" upper="inf"/>')), [],
     ["joint j2 limit upper", "finite number"]),
    ("overflow", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="-1" upper="1e999"/>')), [],
     ["finite number"]),
    ("not-a-number", _robot(GOOD_AB, _joint("j2", "b", "c", body='<origin rpy="0 0 ${pi}"/>' + LIMIT)),
     [], ["joint j2 origin rpy", "expected a number, found '${pi}'"]),
    ("two-numbers", _robot(GOOD_AB, _joint("j2", "b", "c", body='<origin xyz="0 1"/><limit lower="-1" upper="1"/>')),
     [], ["expected 3 numbers"]),
    ("zero-axis", _robot(GOOD_AB, _joint("j2", "b", "c", body='<axis xyz="0 0 0"/><limit lower="-1" upper="1"/>')),
     [], ["joint j2 axis", "zero length"]),
    ("floating", _robot(GOOD_AB, _joint("j2", "b", "c", "floating", "")), [], ["floating", "not supported",
                                                                              "--base"]),
    ("planar", _robot(GOOD_AB, _joint("j2", "b", "c", "planar", "")), [], ["planar", "not supported"]),
    ("unknown-type", _robot(GOOD_AB, _joint("j2", "b", "c", "revolut", "")), [],
     ["unknown joint type 'revolut' (did you mean 'revolute'?)"]),
    ("mimic", _robot(GOOD_AB, _joint("j2", "b", "c", body='<limit lower="-1" upper="1"/><mimic joint="j1"/>')),
     [], ["joint j2", "mimic", "copies 'j1'"]),
    ("implausible", _robot(GOOD_AB, _joint("j2", "b", "c", body='<origin xyz="5000 0 0"/>' + LIMIT)),
     [], ["implausible", "metres"]),
    ("not-utf8", b'<robot name="\xff"/>', [], ["not UTF-8"]),
]


@pytest.mark.parametrize("text, args, fragments", [r[1:] for r in REFUSALS], ids=[r[0] for r in REFUSALS])
def test_refusals_are_one_line_with_exit_2(tmp_path, capsys, text, args, fragments):
    path = tmp_path / "bad.urdf"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    code = cli.main(["build", str(path), "--out", str(tmp_path / "generated"), *args])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ikgen: error: ")
    for fragment in fragments:
        assert fragment in lines[0]
    assert not (tmp_path / "generated").exists()


@pytest.mark.parametrize("raw, name", [("ur5", "ur5"), ("my-arm 2", "my_arm_2"), ("2dof", "robot_2dof"),
                                       ("class", "class_robot"), ("  ", "robot"), ("q", "q_robot")])
def test_robot_names_become_identifiers(raw, name):
    assert sanitise_name(raw) == name


def test_mimic_finger_off_the_chain_is_ignored_but_refused_on_it():
    assert load_urdf(PANDA_URDF, tip="panda_leftfinger").joints[-1].name == "panda_finger_joint1"
    with pytest.raises(DescriptionError, match="panda.urdf:\\d+: joint panda_finger_joint2: mimic"):
        load_urdf(PANDA_URDF, tip="panda_rightfinger")


def test_oversized_file_is_refused_before_parsing(tmp_path):
    from ikgen.description.files import MAX_FILE_BYTES

    path = tmp_path / "big.urdf"
    path.write_text('<robot name="x">' + " " * MAX_FILE_BYTES + "</robot>")
    with pytest.raises(DescriptionError, match="larger than"):
        load_urdf(path)


def test_real_process_exit_code_and_stderr(tmp_path):
    """The real `python -m ikgen build` on a billion-laughs file and on an ambiguous real URDF."""
    bomb = tmp_path / "bomb.urdf"
    bomb.write_text(LAUGHS)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for args in ([str(bomb)], [UR5_URDF]):
        proc = subprocess.run([sys.executable, "-m", "ikgen", "build", *args, "--out", str(tmp_path / "g")],
                              cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2 and proc.stdout == ""
        assert len(proc.stderr.splitlines()) == 1
    assert "ee_link, base, tool0" in proc.stderr and "--tip LINK" in proc.stderr
