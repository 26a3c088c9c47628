"""IK round trips on random DH chains, through the whole pipeline, compared as poses.

Each random chain is a new generated module; compiling its solver would cost ~10 s, so the
property runs in one subprocess with NUMBA_DISABLE_JIT=1: the same loop and kernels, as Python."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from tests.helpers import ROOT

SCRIPT = r'''
import math, os, sys, tempfile
import numpy as np
import pytest
from hypothesis import given, settings, HealthCheck
from hypothesis import strategies as st
from ikgen import api
from ikgen.runtime.lie import rotation_error

def dh_std(a, alpha, d, theta):
    ct, st_, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st_ * ca, st_ * sa, a * ct], [st_, ct * ca, -ct * sa, a * st_], [0, sa, ca, d], [0, 0, 0, 1]])

row = st.tuples(st.floats(-0.6, 0.6), st.sampled_from([0.0, math.pi / 2, -math.pi / 2, 1.0, -2.0]),
                st.floats(-0.4, 0.4), st.booleans())
count = [0]

@settings(max_examples=6, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
@given(rows=st.lists(row, min_size=3, max_size=6), seed=st.integers(0, 2**31))
def check(rows, seed):
    count[0] += 1
    folder = tempfile.mkdtemp()
    lines = ["name: chain%d" % count[0], "convention: standard", "joints:"]
    for i, (a, alpha, d, prismatic) in enumerate(rows):
        kind = "prismatic" if prismatic and i > 0 else "revolute"
        limits = "[0.1, 0.5]" if kind == "prismatic" else "[-pi, pi]"
        lines.append(f"  - {{name: j{i}, type: {kind}, a: {a!r}, alpha: {alpha!r}, d: {d!r}, theta: 0, limits: {limits}}}")
    path = os.path.join(folder, "chain.yaml")
    open(path, "w").write("\n".join(lines) + "\n")
    result = api.build([path], out_dir=os.path.join(folder, "generated"))[0]
    robot = api.import_generated(result.output).robot
    rng = np.random.default_rng(seed)
    for _ in range(2):
        q_true = robot.random_q(rng)
        T = np.eye(4)
        for (a, alpha, d, prismatic), q, kind in zip(rows, q_true, robot.module.JOINT_TYPES):
            T = T @ (dh_std(a, alpha, d + q, 0.0) if kind == "prismatic" else dh_std(a, alpha, d, q))
        assert np.allclose(robot.fk(q_true), T, atol=1e-12)           # generated FK == numpy reference
        res = robot.ik(T, q0=robot.random_q(rng), max_iter=3000, max_restarts=200)
        F = T.copy()
        Tq = np.eye(4)
        for (a, alpha, d, prismatic), q, kind in zip(rows, res.q, robot.module.JOINT_TYPES):
            Tq = Tq @ (dh_std(a, alpha, d + q, 0.0) if kind == "prismatic" else dh_std(a, alpha, d, q))
        reached = np.linalg.norm(Tq[:3, 3] - T[:3, 3]) < 1e-9 and rotation_error(T[:3, :3], Tq[:3, :3]) < 1e-9
        assert res.converged == (reached and robot.within_limits(res.q))  # the flag is honest
        assert reached, (rows, res)  # a pose that was reached once is reachable: IK finds it

check()
print("ok", count[0])
'''


@pytest.mark.slow
def test_ik_round_trips_on_random_dh_chains_reach_the_pose():
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-4000:]
    assert proc.stdout.strip().startswith("ok")
