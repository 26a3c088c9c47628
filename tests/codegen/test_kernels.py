"""Generated kernels against independent references, for every robot file in robots/:
the Jacobian against central finite differences of the generated FK and against sympy's own
lambdified Jacobian; the jitted kernels against their plain-Python bodies."""
from __future__ import annotations

import os

import numpy as np
import pytest
import sympy as sp

from tests.helpers import GENERATED, ROBOTS, sweep
from ikgen.api import import_generated, read_spec, robot_files
from ikgen.symbolic.model import build_model

ROBOT_FILES = sweep(robot_files(ROBOTS), name=lambda path: os.path.basename(path)[:-5])


def _module(path):
    return import_generated(os.path.join(GENERATED, f"{read_spec(path).name}.py"))


def _random_q(robot, rng):
    lower = np.where(robot.continuous, -np.pi, robot.lower)
    upper = np.where(robot.continuous, np.pi, robot.upper)
    return rng.uniform(lower, upper)


def _fd_jacobian(robot, q, h=1e-6):
    """Central differences of the generated FK; pose robots: [dp/dq; vee(dR/dq R^T)]."""
    cols = []
    for i in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[i] = h
        plus, minus = robot.fk(q + dq), robot.fk(q - dq)
        if robot.task == "pose":
            R = robot.fk(q)[:3, :3]
            dp = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
            W = ((plus[:3, :3] - minus[:3, :3]) / (2 * h)) @ R.T
            cols.append(np.concatenate([dp, [W[2, 1], W[0, 2], W[1, 0]]]))
        else:
            cols.append((plus - minus) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("path", ROBOT_FILES, ids=os.path.basename)
def test_jacobian_matches_central_finite_differences(path, rng):
    robot = _module(path).robot
    for _ in range(10):
        q = _random_q(robot, rng)
        J = robot.jacobian(q)
        assert J.shape == (robot.task_dim, robot.dof)
        assert np.allclose(J, _fd_jacobian(robot, q), atol=1e-7, rtol=1e-6)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=os.path.basename)
def test_kernels_match_sympy_lambdify(path, rng):
    module = _module(path)
    robot = module.robot
    model = build_model(read_spec(path))
    f_value = sp.lambdify([model.q], model.task_values, "math")
    f_jac = sp.lambdify([model.q], model.jacobian.tolist(), "math")
    for _ in range(10):
        q = _random_q(robot, rng)
        value = np.array(f_value(q), dtype=float)
        fk = robot.fk(q)
        got = np.concatenate([fk[:3, :3].ravel(), fk[:3, 3]]) if robot.task == "pose" else fk
        assert np.allclose(got, value, atol=1e-12, rtol=1e-12)
        assert np.allclose(robot.jacobian(q), np.array(f_jac(q), dtype=float), atol=1e-12, rtol=1e-12)
        # the fused kernel gives the same numbers as the separate ones
        value_out = np.empty(fk.shape)
        J_out = np.empty((robot.task_dim, robot.dof))
        module.fk_jacobian(q, value_out, J_out)
        assert np.array_equal(value_out, fk) or np.allclose(value_out, fk, atol=1e-15)
        assert np.allclose(J_out, robot.jacobian(q), atol=1e-15)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=os.path.basename)
def test_jitted_kernels_equal_their_python_source(path, rng):
    """Same numbers with and without numba (what NUMBA_DISABLE_JIT=1 would run)."""
    module = _module(path)
    robot = module.robot
    q = _random_q(robot, rng)
    shape = (4, 4) if robot.task == "pose" else (robot.task_dim,)
    a, b = np.empty(shape), np.empty(shape)
    module.fk(q, a)
    module.fk.py_func(q, b)
    assert np.allclose(a, b, atol=1e-14)
    Ja, Jb = np.empty((robot.task_dim, robot.dof)), np.empty((robot.task_dim, robot.dof))
    module.jacobian(q, Ja)
    module.jacobian.py_func(q, Jb)
    assert np.allclose(Ja, Jb, atol=1e-14)


# -- fk_jacobian_trig: the kernel with the roots' own cosines and sines -------------------------

def test_with_joint_trig_reads_each_revolute_joints_cosine_and_sine_and_nothing_else():
    """Only cos(q_i) / sin(q_i) of a revolute joint become trig reads; a prismatic joint, a sum of
    joints and q10 against q1 stay as they were."""
    from ikgen.codegen.kernels import KernelSpec, with_joint_trig

    kernel = KernelSpec(name="fk_jacobian", args=("T_out", "J_out"), doc="d",
                        temps=[("_x0", "math.cos(q0)"), ("_x1", "math.sin(q1)*q2"), ("_x2", "math.cos(q2)"),
                               ("_x3", "math.sin(q0 + q1)"), ("_x4", "math.cos(q10)")],
                        stores=[("T_out[0, 0]", "math.sin(q0)*_x0")], ops=1)
    types = ["revolute", "revolute", "prismatic"] + ["revolute"] * 8
    trig = with_joint_trig(kernel, types)
    n = len(types)
    assert trig.name == "fk_jacobian_trig" and trig.args == ("trig", "T_out", "J_out")
    assert trig.temps == [("_x0", f"trig[{n}]"), ("_x1", f"trig[{2 * n + 1}]*q2"), ("_x2", "math.cos(q2)"),
                          ("_x3", "math.sin(q0 + q1)"), ("_x4", f"trig[{n + 10}]")]
    assert trig.stores == [("T_out[0, 0]", f"trig[{2 * n}]*_x0")]


@pytest.mark.parametrize("name", ["ur5_urdf"] + [pytest.param(name, marks=pytest.mark.slow)
                                                 for name in ("puma560", "stanford", "panda")])
def test_fk_jacobian_trig_is_fk_jacobian_from_the_given_cosines(name):
    """The generated fk_jacobian_trig, given q with its cosines and sines, equals fk_jacobian at q
    to rounding (the UR family, a spherical wrist, a prismatic joint, a free-joint arm); modules
    without a closed form have none."""
    module = import_generated(os.path.join(GENERATED, f"{name}.py"))
    rng = np.random.default_rng(5)
    n = module.DOF
    T1, T2, J1, J2 = np.empty((4, 4)), np.empty((4, 4)), np.empty((6, n)), np.empty((6, n))
    for _ in range(50):
        q = _random_q(module.robot, rng)
        revolute = np.array([t == "revolute" for t in module.JOINT_TYPES])
        trig = np.concatenate([q, np.where(revolute, np.cos(q), np.nan), np.where(revolute, np.sin(q), np.nan)])
        module.fk_jacobian(q, T1, J1)
        module.fk_jacobian_trig(q, trig, T2, J2)
        assert np.allclose(T1, T2, rtol=0, atol=1e-14) and np.allclose(J1, J2, rtol=0, atol=1e-14)
    planar = import_generated(os.path.join(GENERATED, "planar2r.py"))
    assert not hasattr(planar, "fk_jacobian_trig")
