"""Every script in examples/ runs as a newcomer would run it (a fresh process from the
repository root), exits 0 and prints what it promises."""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from tests.helpers import ROOT, cli_env

EXAMPLES = ROOT / "examples"


def run_example(name, timeout=900):
    """``python examples/NAME.py`` from the repository root -> CompletedProcess (text)."""
    return subprocess.run([sys.executable, str(EXAMPLES / f"{name}.py")], cwd=ROOT, env=cli_env(),
                          capture_output=True, text=True, timeout=timeout)


def assert_ran(proc):
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, (proc.returncode, proc.stdout, proc.stderr)
    return proc.stdout


def test_every_example_has_a_test():
    tested = {"lecture_newton", "ur5_full_pose", "control_loop", "control_loop_into", "batch"}
    assert {p.stem for p in EXAMPLES.glob("*.py")} == tested


def test_examples_are_short():
    for path in EXAMPLES.glob("*.py"):
        assert len(path.read_text(encoding="utf-8").splitlines()) < 60, path.name


@pytest.mark.slow  # a fresh process compiles the lecture's arm from the robot file (the cache route)
def test_lecture_newton_prints_every_iterate_and_the_elbow_solution():
    out = assert_ran(run_example("lecture_newton"))
    assert "status: converged after 5 iterations" in out
    iterates = [line for line in out.splitlines() if re.match(r"^\d+\s", line)]
    assert len(iterates) == 6  # the guess and 5 Newton steps
    assert iterates[0].split()[1:3] == ["1.04719755", "1.04719755"]  # (pi/3, pi/3)
    q1, q2 = map(float, re.search(r"answer: theta1 = (\S+), theta2 = (\S+)", out).groups())
    assert abs(q1) < 1e-4 and abs(q2 - 1.5707963) < 1e-4  # (0, pi/2)


@pytest.mark.slow  # a fresh process compiles the UR5's solver
def test_ur5_full_pose_reaches_the_pose_by_fk():
    out = assert_ran(run_example("ur5_full_pose"))
    assert "status: converged" in out
    assert "pose reached: yes" in out


@pytest.mark.slow  # a fresh process compiles the UR5's solver
def test_control_loop_follows_the_circle_in_small_joint_steps():
    out = assert_ran(run_example("control_loop"))
    assert "0 not converged" in out
    step = float(re.search(r"max joint step between cycles: (\S+) rad", out).group(1))
    assert step < 0.1  # warm starts stay on the same branch
    assert re.search(r"solve time: median \S+ us", out)


@pytest.mark.slow  # a fresh process compiles the UR5's solver
def test_control_loop_into_follows_the_circle_without_allocating_per_cycle():
    out = assert_ran(run_example("control_loop_into"))
    assert "0 not converged" in out
    step, error = map(float, re.search(r"max joint step between cycles: (\S+) rad; max position error: (\S+) m",
                                       out).groups())
    assert step < 0.1 and error < 1e-9
    assert re.search(r"solve time: median \S+ us", out)


@pytest.mark.slow  # compiles the parallel batch kernel in a fresh process
def test_batch_solves_ten_thousand_ur5_targets():
    out = assert_ran(run_example("batch"))
    assert re.search(r"10000 UR5 problems in \S+ ms: [\d,]+ solves/s", out)
    assert "success rate: 100.0 % (checked by FK: 100.0 %)" in out
