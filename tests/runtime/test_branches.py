"""Branch labels of closed-form answers (AllSolutions.branches): shoulder, elbow and wrist signs
for the UR family and the spherical-wrist arms with axes 2, 3 parallel (Puma 560).

Judged without the labels' own formulas: the answers of one target carry distinct labels (two
answers that took the same root of every two-root subproblem would be one answer), and the label
of a configuration is a property of the configuration, not of the target: a configuration and a
small move of it (the same branch) get the same label from their two targets."""
from __future__ import annotations

import numpy as np
import pytest


def _robot(name):
    import importlib

    return importlib.import_module(f"generated.{name}").robot


def _label_of(robot, q):
    """The label ik_all gives q among the answers of fk(q) (q is one of them)."""
    sols = robot.ik_all(robot.fk(q))
    d = np.abs((sols.q - q + np.pi) % (2 * np.pi) - np.pi).max(axis=1)
    k = int(np.argmin(d))
    assert d[k] < 1e-7
    return tuple(sols.branches[k])


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "puma560"])
def test_the_answers_of_a_target_carry_distinct_labels(name):
    robot = _robot(name)
    rng = np.random.default_rng(5)
    counts = set()
    for _ in range(100):
        sols = robot.ik_all(robot.fk(robot.random_q(rng)))
        labels = sols.branches
        assert labels.shape == (len(sols), 3) and labels.dtype == np.int8
        assert set(np.unique(labels)) <= {-1, 1}
        assert len({tuple(b) for b in labels}) == len(sols)
        counts.add(len(sols))
    assert max(counts) >= 6  # targets with many answers were met: the labels told them apart


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "puma560"])
def test_a_configuration_keeps_its_label_under_a_small_move(name):
    robot = _robot(name)
    rng = np.random.default_rng(6)
    for _ in range(50):
        q = robot.random_q(rng)
        q = np.clip(q, robot.lower + 0.01, robot.upper - 0.01)
        moved = q + rng.uniform(-1e-3, 1e-3, robot.dof)
        assert _label_of(robot, q) == _label_of(robot, moved)


@pytest.mark.slow
def test_arms_without_two_root_branches_have_none():
    robot = _robot("stanford")  # its q1, q2 come from sp2 and q3 from a quadratic in a length
    assert robot.ik_all(robot.fk(robot.default_q0)).branches is None


@pytest.mark.slow
def test_cli_all_prints_the_labels_and_the_completeness():
    import json

    from tests.helpers import ROBOTS, run_cli

    proc = run_cli("solve", ROBOTS / "ur5.yaml", "--target", "0.3", "0.2", "0.4", "--rpy", "pi", "0", "0", "--all",
                   "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["complete"] is True and out["method"] == "closed_form:three_parallel"
    labels = [tuple(s["branch"][k] for k in ("shoulder", "elbow", "wrist")) for s in out["solutions"]]
    assert len(set(labels)) == out["count"] >= 2
    text = run_cli("solve", ROBOTS / "ur5.yaml", "--target", "0.3", "0.2", "0.4", "--rpy", "pi", "0", "0", "--all")
    assert "(the complete set)" in text.stdout and "shoulder" in text.stdout



@pytest.mark.slow  # compiles the arms' ik_all (60-80 s from a cold cache), as the tests above
@pytest.mark.parametrize("name", ["ur5", "puma560"])
def test_the_labels_are_of_the_call_s_target_after_the_caller_reuses_its_array(name):
    """A control loop fills one target array in place call after call: answers kept from an
    earlier call still carry the labels of the target they were found for."""
    from ikgen.runtime.branches import BRANCH_FUNCTIONS

    robot = _robot(name)
    rng = np.random.default_rng(8)
    calls = (robot.ik_all, robot.all_solver(),
             lambda T: robot.ik_all(T, q0=robot.default_q0.tolist()))  # a list q0: the checked path
    changed = 0
    for call in calls:
        for _ in range(10):
            T = robot.fk(robot.random_q(rng))
            fresh = robot.ik_all(T.copy())
            expected = {tuple(np.round(q, 6)): tuple(b) for q, b in zip(fresh.q, fresh.branches)}
            sols = call(T)
            T[...] = robot.fk(robot.random_q(rng))  # the next target, written into the same array
            labels = sols.branches
            assert len(labels) == len(expected)
            for q, b in zip(sols.q, labels):
                assert tuple(b) == expected[tuple(np.round(q, 6))]
            stale = BRANCH_FUNCTIONS[robot.module.CLOSED_FORM](robot.module.CLOSED_FORM_GEOMETRY, T, sols.q)
            changed += bool((stale != labels).any())  # what labels read from the overwritten array are
    assert changed  # the test would have seen labels read from the overwritten array
