"""MJCF input: the chain read through MuJoCo's compiler has MuJoCo's own forward kinematics.

Judged by MuJoCo's ``mj_kinematics`` (body xpos/xmat or site_xpos/site_xmat, relative to the
base body) at random configurations, to 1e-12: the committed generated modules of the vendored
Menagerie arms, and a hand-made file using degrees, euler sequences, every orientation form,
default classes, includes, joint ref and anchors, a slide, two joints in one body and an absent
mesh file. IK on an MJCF arm is judged by MuJoCo's FK of the answer.
"""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import ikgen  # noqa: E402
from ikgen.api import import_generated  # noqa: E402
from ikgen.description.mjcf_source import compile_without_assets  # noqa: E402
from tests.helpers import ROOT  # noqa: E402

FILES = ROOT / "tests" / "description" / "mjcf_files"
FEATURES = FILES / "features.xml"
MJCF = ROOT / "robots" / "mjcf"
VENDORED = [  # (generated module, file, base body, tip body or site)
    ("ur5e_mjcf", MJCF / "universal_robots_ur5e" / "ur5e.xml", "base", "wrist_3_link"),
    ("panda_mjcf", MJCF / "franka_emika_panda" / "panda_nohand.xml", "link0", "attachment_site"),
    ("gen3_mjcf", MJCF / "kinova_gen3" / "gen3.xml", "base_link", "pinch_site"),
]
FK_TOL = 1e-12


class MujocoFK:
    """T_base_tip(qpos) by MuJoCo's mj_kinematics on the model compiled without its assets."""

    def __init__(self, path, base, tip):
        self.model = compile_without_assets(str(path))[3]
        self.data = mujoco.MjData(self.model)
        self.base = self.model.body(base).id
        try:
            self.site, self.tip = self.model.site(tip).id, None
        except KeyError:
            self.site, self.tip = None, self.model.body(tip).id

    def random_q(self, rng):
        m = self.model
        lo = np.where(m.jnt_limited, m.jnt_range[:, 0], -math.pi)
        hi = np.where(m.jnt_limited, m.jnt_range[:, 1], math.pi)
        return rng.uniform(lo, hi)

    def __call__(self, q):
        d = self.data
        d.qpos[:] = q
        mujoco.mj_kinematics(self.model, d)
        T_world_base = _frame(d.xpos[self.base], d.xmat[self.base])
        T_world_tip = _frame(d.site_xpos[self.site], d.site_xmat[self.site]) if self.site is not None \
            else _frame(d.xpos[self.tip], d.xmat[self.tip])
        return np.linalg.solve(T_world_base, T_world_tip)


def _frame(pos, mat):
    T = np.eye(4)
    T[:3, :3] = np.asarray(mat).reshape(3, 3)
    T[:3, 3] = pos
    return T


def _rot(axis, angle):
    x, y, z = axis
    c, s, v = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return np.array([[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
                     [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
                     [z * x * v - y * s, z * y * v + x * s, c + z * z * v]])


def _number(value):
    return {"pi/2": math.pi / 2, "-pi/2": -math.pi / 2, "pi": math.pi, "-pi": -math.pi}.get(value, value)


def spec_fk(spec, q):
    """The spec's chain evaluated with numpy (origin xyz + rpy, then the joint's motion)."""
    T = np.eye(4)
    for link in spec.chain:
        r, p, y = (float(_number(v)) for v in link.origin.rpy)
        origin = np.eye(4)
        origin[:3, :3] = _rot((0, 0, 1), y) @ _rot((0, 1, 0), p) @ _rot((1, 0, 0), r)
        origin[:3, 3] = link.origin.xyz
        T = T @ origin
        if link.joint is not None:
            motion = np.eye(4)
            if spec.joints[link.joint].type == "prismatic":
                motion[:3, 3] = np.array(link.axis) * q[link.joint]
            else:
                motion[:3, :3] = _rot(link.axis, q[link.joint])
            T = T @ motion
    return T


# -- the reader on a file that uses every frame and default feature ----------------------------------
@pytest.mark.parametrize("base, tip", [(None, "tool"), ("base", "tool"), ("l1", "l4"), ("l2", "tool")])
def test_features_file_matches_mj_kinematics(base, tip):
    spec = ikgen.read_spec(FEATURES, base=base, tip=tip)
    reference = MujocoFK(FEATURES, base or "world", tip)
    m = reference.model
    moving = [j for j in range(m.njnt) if m.jnt_bodyid[j] in _bodies_between(m, reference)]
    assert [j.name for j in spec.joints] == [m.joint(j).name for j in moving]
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(200):
        qpos = reference.random_q(rng)
        q = qpos[moving]
        worst = max(worst, np.abs(spec_fk(spec, q) - reference(qpos)).max())
    assert worst < FK_TOL, worst


def _bodies_between(m, reference):
    tip = reference.tip if reference.tip is not None else int(m.site_bodyid[reference.site])
    out = set()
    while tip != reference.base:
        out.add(tip)
        tip = int(m.body_parentid[tip])
    return out


def test_features_file_units_ref_and_kinds_are_mujocos():
    spec = ikgen.read_spec(FEATURES, tip="tool")
    by_name = {j.name: j for j in spec.joints}
    assert by_name["j1"].lower == pytest.approx(-math.radians(170), abs=1e-15)   # degrees, from the class
    assert by_name["j2"].upper == pytest.approx(math.radians(80), abs=1e-15)
    assert by_name["j3"].continuous and by_name["j3"].type == "revolute"         # limited="false"
    assert (by_name["s4"].type, by_name["s4"].lower, by_name["s4"].upper) == ("prismatic", -0.1, 0.2)  # not degrees
    # at qpos = qpos0 (= ref) the chain is in the pose the file draws; at qpos = 0 it is not
    reference = MujocoFK(FEATURES, "world", "tool")
    qpos0 = reference.model.qpos0.copy()
    assert np.abs(spec_fk(spec, qpos0) - reference(qpos0)).max() < FK_TOL
    assert qpos0[0] == pytest.approx(math.radians(20)) and qpos0[3] == 0.05


def test_missing_mesh_files_are_not_needed():
    with pytest.raises(ValueError, match="absent.stl|no_such_folder"):
        mujoco.MjModel.from_xml_path(str(FEATURES))   # MuJoCo itself needs the mesh to compile the model
    assert ikgen.read_spec(FEATURES, tip="tool").dof == 5


# -- the vendored Menagerie arms: committed generated code against MuJoCo -------------------------
@pytest.mark.parametrize("name, path, base, tip", VENDORED, ids=[v[0] for v in VENDORED])
def test_generated_fk_of_vendored_arms_matches_mj_kinematics(name, path, base, tip):
    module = import_generated(os.path.join(ROOT, "generated", f"{name}.py"))
    reference = MujocoFK(path, base, tip)
    assert tuple(module.JOINT_NAMES) == tuple(reference.model.joint(j).name for j in range(reference.model.njnt))
    assert np.allclose(module.Q_LOWER, np.where(reference.model.jnt_limited, reference.model.jnt_range[:, 0], -math.pi))
    rng = np.random.default_rng(11)
    out, worst = np.zeros((4, 4)), 0.0
    for _ in range(200):
        q = reference.random_q(rng)
        module.fk.py_func(q, out)     # the generated code itself, without a numba compile
        worst = max(worst, np.abs(out - reference(q)).max())
    assert worst < FK_TOL, (name, worst)


def test_yaml_reference_and_direct_file_give_the_same_chain():
    by_yaml = ikgen.read_spec(ROOT / "robots" / "panda_mjcf.yaml")
    direct = ikgen.read_spec(VENDORED[1][1], base="link0", tip="attachment_site")
    assert by_yaml.chain == direct.chain and by_yaml.joints == direct.joints
    assert by_yaml.name == "panda_mjcf" and direct.name == "panda"


@pytest.mark.slow
def test_build_of_an_mjcf_file_generates_mujocos_fk(tmp_path):
    """The whole path (sympy model, printed kernels) on the features file, built by the CLI."""
    from tests.helpers import run_cli

    out = tmp_path / "out"
    proc = run_cli("build", FEATURES, "--base", "base", "--tip", "tool", "--out", out)
    assert proc.returncode == 0, proc.stderr
    module = import_generated(str(out / "features.py"))
    reference = MujocoFK(FEATURES, "base", "tool")
    rng = np.random.default_rng(5)
    result = np.zeros((4, 4))
    for _ in range(200):
        q = reference.random_q(rng)
        module.fk.py_func(q, result)
        assert np.abs(result - reference(q)).max() < FK_TOL
        J = np.zeros((6, 5))
        module.jacobian.py_func(q, J)
        assert np.isfinite(J).all()


@pytest.mark.slow
def test_ik_on_an_mjcf_arm_reaches_mujocos_pose():
    """Targets from MuJoCo's FK; each answer judged by MuJoCo's FK of it, not by the solver's flag."""
    robot = import_generated(os.path.join(ROOT, "generated", "ur5e_mjcf.py")).robot
    reference = MujocoFK(*VENDORED[0][1:])
    rng = np.random.default_rng(21)
    reached = 0
    for _ in range(200):
        target = reference(reference.random_q(rng))
        result = robot.ik(target, q0=robot.random_q(rng))
        T = reference(result.q)
        rot = np.linalg.norm(T[:3, :3] - target[:3, :3])
        reached += bool(np.abs(T[:3, 3] - target[:3, 3]).max() < 1e-9 and rot < 1e-9 and robot.within_limits(result.q))
    assert reached >= 190, reached


def test_actuators_muscles_keyframes_and_geom_wrapping_tendons_do_not_stop_the_chain(tmp_path):
    path = tmp_path / "muscle.xml"
    path.write_text("""<mujoco model="muscle">
  <worldbody>
    <body name="a"><joint name="j1" axis="0 0 1" range="-1 1"/><geom name="pulley" size="0.05"/><site name="s1"/>
      <body name="b" pos="1 0 0"><joint name="j2" axis="0 1 0" range="-1 1"/><site name="s2" pos="0.2 0 0"/></body>
    </body>
  </worldbody>
  <tendon><spatial name="cable"><site site="s1"/><geom geom="pulley"/><site site="s2"/></spatial></tendon>
  <actuator><muscle name="m" tendon="cable"/><motor joint="j1"/></actuator>
  <sensor><touch site="s1"/></sensor>
  <keyframe><key name="home" qpos="0.1 0.2" act="0.5"/></keyframe>
</mujoco>
""")
    spec = ikgen.read_spec(path, tip="s2")
    assert [j.name for j in spec.joints] == ["j1", "j2"]
    reference = MujocoFK(path, "world", "s2")
    q = np.array([0.3, -0.4])
    assert np.abs(spec_fk(spec, q) - reference(q)).max() < FK_TOL
    # the same cable tied by an equality constraint couples the chain: refused in one line
    tied = tmp_path / "tied.xml"
    tied.write_text(path.read_text().replace("<actuator>", '<equality><tendon tendon1="cable"/></equality><actuator>'))
    with pytest.raises(ikgen.errors.DescriptionError, match="ties site 's1' on the chain"):
        ikgen.read_spec(tied, tip="s2")


@pytest.mark.parametrize("path", sorted({v[1] for v in VENDORED}))
def test_every_vendored_menagerie_file_has_its_licence_beside_it(path):
    folder = os.path.dirname(path)
    with open(os.path.join(folder, "LICENSE"), encoding="utf-8") as fh:
        text = fh.read()
    assert "Redistribution and use" in text or "Apache License" in text
    with open(os.path.join(ROOT, "robots", "mjcf", "NOTICE.md"), encoding="utf-8") as fh:
        notice = fh.read()
    assert os.path.basename(folder) + "/LICENSE" in notice
