"""The robot library in robots/: every generated module against independent references.

The references here are plain numpy written from the textbook formulas (the closed-form DH link
matrices of Spong and of Craig, multiplied out), fed from the robot file read with yaml.safe_load,
so neither ikgen's spec builder nor its sympy layer is involved on the reference side. Published
poses pin the numbers in the files themselves (a wrong sign in a robot file would pass the
DH-product test, not these).
"""
from __future__ import annotations

import math
import os
import tempfile

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ikgen import api
from ikgen.description.expr import evaluate
from ikgen.runtime.lie import rotation_error
from tests.helpers import ROOT

ROBOT_FILES = sorted((ROOT / "robots").glob("*.yaml"))


def _doc(path):
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


DH_FILES = [p for p in ROBOT_FILES if "convention" in _doc(p)]


def _robot(path):
    """The committed generated module's Robot for a robot file."""
    name = _doc(path)["name"]
    return api.import_generated(ROOT / "generated" / f"{name}.py").robot


# -- independent numpy reference ------------------------------------------------------------------
def dh_standard(a, alpha, d, theta):
    """Standard DH link matrix, Spong et al. eq. (3.10): Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)."""
    ct, st_, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st_ * ca, st_ * sa, a * ct],
                     [st_, ct * ca, -ct * sa, a * st_],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_modified(a, alpha, d, theta):
    """Modified DH link matrix, Craig eq. (3.6): Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d)."""
    ct, st_, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st_, 0.0, a],
                     [st_ * ca, ct * ca, -sa, -sa * d],
                     [st_ * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def xyz_rpy(xyz, rpy):
    """URDF origin: translate by xyz, rotate by Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = xyz
    return T


class ReferenceChain:
    """A DH robot file evaluated with numpy only."""

    def __init__(self, doc):
        self.values = {}
        for key, value in (doc.get("parameters") or {}).items():
            self.values[key] = evaluate(value, self.values)
        ev = self.eval
        self.convention = doc["convention"]
        self.task = doc.get("task", "pose")
        self.rows = [(j.get("type", "revolute"), ev(j["a"]), ev(j["alpha"]), ev(j["d"]), ev(j["theta"]))
                     for j in doc["joints"]]
        self.lower = np.array([ev(j["limits"][0]) if "limits" in j else -math.pi for j in doc["joints"]])
        self.upper = np.array([ev(j["limits"][1]) if "limits" in j else math.pi for j in doc["joints"]])
        self.base = self._transform(doc.get("base"))
        self.tool = self._transform(doc.get("tool"))

    def eval(self, value):
        return evaluate(value, self.values)

    def _transform(self, node):
        if not node:
            return np.eye(4)
        return xyz_rpy([self.eval(v) for v in node.get("xyz", (0, 0, 0))],
                       [self.eval(v) for v in node.get("rpy", (0, 0, 0))])

    def pose(self, q):
        link = dh_standard if self.convention == "standard" else dh_modified
        T = self.base.copy()
        for (jtype, a, alpha, d, theta), qi in zip(self.rows, q):
            if jtype == "prismatic":
                T = T @ link(a, alpha, d + qi, theta)
            else:
                T = T @ link(a, alpha, d, theta + qi)
        return T @ self.tool

    def fk(self, q):
        T = self.pose(q)
        return T[:3, 3] if self.task == "position" else T

    def random_q(self, rng):
        return rng.uniform(self.lower, self.upper)


def _ids(paths):
    return [p.stem for p in paths]


# -- (a) generated FK == numpy DH product, every DH robot ------------------------------------------
@pytest.mark.parametrize("path", DH_FILES, ids=_ids(DH_FILES))
def test_generated_fk_matches_numpy_dh_product(path):
    ref = ReferenceChain(_doc(path))
    robot = _robot(path)
    np.testing.assert_allclose(robot.lower, ref.lower, rtol=0, atol=1e-15)
    np.testing.assert_allclose(robot.upper, ref.upper, rtol=0, atol=1e-15)
    rng = np.random.default_rng(1)
    for _ in range(25):
        q = ref.random_q(rng)
        np.testing.assert_allclose(robot.fk(q), ref.fk(q), rtol=0, atol=1e-12)


# -- (b) published poses ------------------------------------------------------------------------
def _assert_pose(T, R, p, atol=1e-12):
    np.testing.assert_allclose(T[:3, 3], p, rtol=0, atol=atol)
    np.testing.assert_allclose(T[:3, :3], R, rtol=0, atol=atol)


def test_puma560_zero_pose_from_corke():
    """Corke, Robotics, Vision and Control (Springer), Puma 560 section: p560.fkine(qz) is the
    identity rotation with translation (0.4521, -0.1500, 0.4318) = (a2 + a3, -d3, d4)."""
    robot = _robot(ROOT / "robots/puma560.yaml")
    _assert_pose(robot.fk(np.zeros(6)), np.eye(3), [0.4521, -0.15005, 0.4318])


def test_puma560_ready_pose():
    """qr = (0, pi/2, -pi/2, 0, 0, 0), Corke's 'READY' pose (mdl_puma560.m), arm straight up:
    upper arm a2 and forearm d4 both vertical, a3 along x and d3 along -y; the q2 and q3 turns
    cancel, so the wrist keeps the base orientation (derived by hand from the DH table)."""
    robot = _robot(ROOT / "robots/puma560.yaml")
    T = robot.fk(np.array([0, math.pi / 2, -math.pi / 2, 0, 0, 0]))
    _assert_pose(T, np.eye(3), [0.0203, -0.15005, 0.4318 + 0.4318])


def test_panda_flange_at_zero_from_franka_table():
    """Franka's DH table at q = 0: flange at x = a4 + a5 + a7 = 0.088, z = d1 + d3 + d5 - d_flange
    = 0.926 m (the flange looks down: R = Rx(pi)). The same number is panda_link8 at q = 0 in
    Franka's URDF (franka_description)."""
    robot = _robot(ROOT / "robots/panda.yaml")
    _assert_pose(robot.fk(np.zeros(7)), np.diag([1.0, -1.0, -1.0]), [0.088, 0.0, 0.926])


def test_iiwa14_zero_position_from_kuka_dimensions():
    """KUKA LBR iiwa 14 R820 specification, dimension drawing: in the zero position the arm
    stands straight up and the mounting flange is 360 + 420 + 400 + 126 = 1306 mm above the base."""
    robot = _robot(ROOT / "robots/iiwa14.yaml")
    _assert_pose(robot.fk(np.zeros(7)), np.eye(3), [0.0, 0.0, 1.306])


def test_ur5_zero_pose():
    """UR's DH table at q = 0 (derived by hand): the arm stretched along -x, tool at
    (a2 + a3, -(d4 + d6), d1 - d5), tool z axis along -y of the base."""
    robot = _robot(ROOT / "robots/ur5.yaml")
    R = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    _assert_pose(robot.fk(np.zeros(6)), R, [-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465])


def test_stanford_matches_spong_closed_form():
    """Spong, Hutchinson & Vidyasagar, Robot Modeling and Control (2006), Sec. 3.3 (Stanford
    manipulator): the closed-form T_0^6 entries r_ij and d_x, d_y, d_z, there with d1 = 0; our
    file has the column d1 = 0.412 under joint 2, which only adds d1 to d_z."""
    robot = _robot(ROOT / "robots/stanford.yaml")
    d1, d2, d6 = 0.412, 0.154, 0.263
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = robot.random_q(rng)
        c1, c2, c4, c5, c6 = (math.cos(q[i]) for i in (0, 1, 3, 4, 5))
        s1, s2, s4, s5, s6 = (math.sin(q[i]) for i in (0, 1, 3, 4, 5))
        d3 = q[2]
        R = np.array([
            [c1 * (c2 * (c4 * c5 * c6 - s4 * s6) - s2 * s5 * c6) - s1 * (s4 * c5 * c6 + c4 * s6),
             c1 * (-c2 * (c4 * c5 * s6 + s4 * c6) + s2 * s5 * s6) - s1 * (-s4 * c5 * s6 + c4 * c6),
             c1 * (c2 * c4 * s5 + s2 * c5) - s1 * s4 * s5],
            [s1 * (c2 * (c4 * c5 * c6 - s4 * s6) - s2 * s5 * c6) + c1 * (s4 * c5 * c6 + c4 * s6),
             s1 * (-c2 * (c4 * c5 * s6 + s4 * c6) + s2 * s5 * s6) + c1 * (-s4 * c5 * s6 + c4 * c6),
             s1 * (c2 * c4 * s5 + s2 * c5) + c1 * s4 * s5],
            [-s2 * (c4 * c5 * c6 - s4 * s6) - c2 * s5 * c6,
             s2 * (c4 * c5 * s6 + s4 * c6) + c2 * s5 * s6,
             -s2 * c4 * s5 + c2 * c5]])
        p = [c1 * s2 * d3 - s1 * d2 + d6 * (c1 * c2 * c4 * s5 + c1 * c5 * s2 - s1 * s4 * s5),
             s1 * s2 * d3 + c1 * d2 + d6 * (c1 * s4 * s5 + c2 * c4 * s1 * s5 + c5 * s1 * s2),
             d1 + c2 * d3 + d6 * (c2 * c5 - c4 * s2 * s5)]
        _assert_pose(robot.fk(q), R, p)


def test_scara_matches_spong_closed_form():
    """Spong, Hutchinson & Vidyasagar (2006), Sec. 3.3 (SCARA manipulator): T_0^4 has rotation
    [[c12 c4 + s12 s4, -c12 s4 + s12 c4, 0], [s12 c4 - c12 s4, -s12 s4 - c12 c4, 0], [0, 0, -1]] and
    origin (a1 c1 + a2 c12, a1 s1 + a2 s12, -d3 - d4); here d4 = 0 and the column d1 = 0.387 m adds to z.
    Cobra 600 data sheet: reach a1 + a2 = 0.600 m at q = 0."""
    robot = _robot(ROOT / "robots/scara.yaml")
    a1, a2, d1 = 0.325, 0.275, 0.387
    np.testing.assert_allclose(robot.fk(np.zeros(4))[:3, 3], [0.600, 0.0, d1], rtol=0, atol=1e-12)
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = robot.random_q(rng)
        c1, s1 = math.cos(q[0]), math.sin(q[0])
        c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
        c4, s4 = math.cos(q[3]), math.sin(q[3])
        R = np.array([[c12 * c4 + s12 * s4, -c12 * s4 + s12 * c4, 0],
                      [s12 * c4 - c12 * s4, -s12 * s4 - c12 * c4, 0],
                      [0, 0, -1]])
        _assert_pose(robot.fk(q), R, [a1 * c1 + a2 * c12, a1 * s1 + a2 * s12, d1 - q[2]])


@pytest.mark.parametrize("name, links", [("planar2r", (1.0, 1.0)), ("planar3r", (1.0, 1.0, 0.5))])
def test_planar_fk_form_matches_a_dh_chain(name, links):
    """A planar nR arm is the standard-DH chain a_i = L_i, alpha_i = d_i = theta_i = 0
    (Spong et al. Example 3.1 for n = 2); its tip (x, y) is the origin of the last frame."""
    robot = _robot(ROOT / f"robots/{name}.yaml")
    assert robot.task_names == ("x", "y")
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = robot.random_q(rng)
        T = np.eye(4)
        for L, qi in zip(links, q):
            T = T @ dh_standard(L, 0.0, 0.0, qi)
        np.testing.assert_allclose(robot.fk(q), T[:2, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.points(q)[-1], T[:2, 3], rtol=0, atol=1e-12)


# -- (c) the Jacobian against central differences is in tests/test_kernels.py, for every robot -----


# -- (d) random DH chains built through ikgen.api.build ----------------------------------------------
_ALPHAS = st.one_of(st.sampled_from(["0", "pi/2", "-pi/2", "pi", "pi/3", "-2*pi/3"]),
                    st.floats(-math.pi, math.pi).map(lambda x: round(x, 6)))
_LENGTHS = st.one_of(st.just(0.0), st.floats(-1.0, 1.0).map(lambda x: round(x, 6)))


@st.composite
def dh_chains(draw):
    n = draw(st.integers(1, 7))
    joints = []
    for i in range(n):
        prismatic = draw(st.booleans())
        joints.append({
            "name": f"j{i}", "type": "prismatic" if prismatic else "revolute",
            "a": draw(_LENGTHS), "alpha": draw(_ALPHAS), "d": draw(_LENGTHS),
            "theta": draw(st.one_of(st.just(0.0), st.floats(-math.pi, math.pi).map(lambda x: round(x, 6)))),
            "limits": [-0.5, 0.8] if prismatic else [-2.5, 2.0]})
    doc = {"name": "randomchain", "convention": draw(st.sampled_from(["standard", "modified"])),
           "joints": joints}
    if draw(st.booleans()):
        doc["task"] = "position"
    if draw(st.booleans()):
        doc["tool"] = {"xyz": [draw(_LENGTHS) for _ in range(3)], "rpy": [draw(_ALPHAS) for _ in range(3)]}
    if draw(st.booleans()):
        doc["base"] = {"xyz": [draw(_LENGTHS) for _ in range(3)], "rpy": [draw(_ALPHAS) for _ in range(3)]}
    return doc


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=dh_chains(), seed=st.integers(0, 2**31 - 1))
def test_random_dh_chain_generated_fk_matches_numpy(doc, seed):
    with tempfile.TemporaryDirectory(prefix="ikgen-robots-") as tmp:
        src = os.path.join(tmp, "randomchain.yaml")
        with open(src, "w", encoding="utf-8") as fh:
            yaml.safe_dump(doc, fh)
        [result] = api.build([src], out_dir=os.path.join(tmp, "generated"))
        module = api.import_generated(result.output)
        ref = ReferenceChain(doc)
        rng = np.random.default_rng(seed)
        # the generated kernel's Python body (numba's py_func): a numba compile per random chain
        # would cost ~1 s each; the compiled kernels of the library robots are tested above
        fk = module.fk.py_func
        out = np.empty((4, 4) if module.TASK == "pose" else (module.TASK_DIM,))
        for _ in range(3):
            q = ref.random_q(rng)
            fk(q, out)
            np.testing.assert_allclose(out, ref.fk(q), rtol=0, atol=1e-11)


# -- (e) IK round trips -----------------------------------------------------------------------------
TOL = 1e-9


def check_answer(robot, target, q):
    """(ok, position error, orientation error) of an IK answer, from FK of the answer."""
    F = robot.fk(q)
    inside = robot.within_limits(q)
    if robot.task == "pose":
        pos = float(np.linalg.norm(F[:3, 3] - target[:3, 3]))
        rot = rotation_error(target[:3, :3], F[:3, :3])
    else:
        pos, rot = float(np.max(np.abs(F - target))), 0.0
    return inside and pos < TOL and rot < TOL, pos, rot


# the fast subset keeps the one robot whose solver it compiles anyway
FAST_ROBOTS = ("planar2r",)


@pytest.mark.parametrize("path", [pytest.param(p, marks=() if p.stem in FAST_ROBOTS else pytest.mark.slow)
                                  for p in ROBOT_FILES], ids=_ids(ROBOT_FILES))
def test_ik_round_trips(path):
    robot = _robot(path)
    rng = np.random.default_rng(6)
    for k in range(4):
        target = robot.fk(robot.random_q(rng))
        q0 = robot.random_q(rng)
        result = robot.ik(target, q0=q0, tol=1e-10, seed=k)
        ok, pos, rot = check_answer(robot, target, result.q)
        assert ok, (f"{robot.name}: problem {k}: status {result.status}, position error {pos:.3g}, "
                    f"orientation error {rot:.3g}, within limits {robot.within_limits(result.q)}")
