"""ikgen solve's answer-choice flags (--rest, --rest-weight, --limit-margin, --lock, --max-step):
they reach the solve, the JSON output carries them, --help shows an example of each, and a bad
value is one line naming the flag with exit code 2."""
from __future__ import annotations

import json

import numpy as np
import pytest

from ikgen import cli
from tests.helpers import ROOT

ARM = ("generated/planar2r.py", "--target", "1", "1")


def solve(capsys, monkeypatch, *args):
    monkeypatch.chdir(ROOT)
    code = cli.main(["solve", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_lock_holds_the_joint_and_json_carries_the_choice(capsys, monkeypatch, planar2r):
    code, out, err = solve(capsys, monkeypatch, *ARM, "--lock", "theta1=0", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["q"][0] == 0.0  # exactly the locked value
    assert data["choice"]["locked"] == {"theta1": 0.0}
    expected = planar2r.ik([1.0, 1.0], locked={"theta1": 0.0})
    assert data["q"] == expected.q.tolist()


def test_rest_margin_and_max_step_reach_the_solve(capsys, monkeypatch, planar2r):
    code, out, err = solve(capsys, monkeypatch, *ARM, "--guess", "0.1", "1.5", "--rest", "0", "pi/2",
                           "--rest-weight", "2", "--limit-margin", "--max-step", "0.5", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["choice"] == {"rest": [0.0, 1.5707963267948966], "rest_weight": 2.0, "limit_margin": True,
                              "locked": {}, "max_step": 0.5}
    expected = planar2r.ik([1.0, 1.0], q0=[0.1, 1.5], rest=[0.0, 1.5707963267948966], rest_weight=2.0,
                           limit_margin=True, max_step=0.5)
    assert data["q"] == expected.q.tolist() and data["status"] == "converged"


def test_max_step_refusal_exits_1_with_the_status(capsys, monkeypatch, planar2r):
    code, out, err = solve(capsys, monkeypatch, *ARM, "--guess", "2.5", "-2", "--max-step", "0.1", "--json")
    assert code == 1
    assert json.loads(out)["status"] == "beyond_max_step"


@pytest.mark.parametrize("args, expected", [
    (("--lock", "elbow=1"), "--lock: 'elbow' is not a joint of 'planar2r'; joints: theta1, theta2"),
    (("--lock", "theta1"), "expected NAME=VALUE (e.g. panda_joint7=0.3), found 'theta1'"),
    (("--lock", "theta1=1", "--lock", "theta1=2"), "--lock: a joint is named twice (theta1, theta1)"),
    (("--max-step", "0"), "--max-step: expected a positive number (rad or m) or None, found 0.0"),
    (("--rest", "0.1"), "--rest: expected 2 joint values (theta1, theta2), found 1"),
    (("--rest-weight", "-1"), "--rest-weight: expected a positive finite number, found -1.0"),
])
def test_a_bad_choice_flag_is_one_line(capsys, monkeypatch, planar2r, args, expected):
    code, out, err = solve(capsys, monkeypatch, *ARM, *args)
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], err


def test_help_shows_an_example_of_each_choice_flag(capsys):
    assert cli.main(["solve", "--help"]) == 0
    out = capsys.readouterr().out
    for example in ("--rest 0 0 0 -1.5 0 1.8 0.8 --rest-weight 1", "--limit-margin", "--lock panda_joint7=0.3",
                    "--max-step 0.5"):
        assert example in out


@pytest.mark.slow  # compiles the Panda's solver
def test_all_with_lock_lists_every_answer_with_the_joint_held(capsys, monkeypatch):
    from generated import panda

    q = np.array([0.3, -0.4, 0.2, -1.9, 0.4, 1.6, 0.3])
    T = panda.robot.fk(q)
    matrix = [repr(float(v)) for v in T.ravel()]
    code, out, err = solve(capsys, monkeypatch, "generated/panda.py", "--matrix", *matrix,
                           "--lock", "panda_joint7=0.3", "--all", "--json")
    assert code == 0, err
    data = json.loads(out)
    expected = panda.robot.ik_all(T, free={"panda_joint7": 0.3})
    assert data["count"] == len(expected) >= 1
    assert all(s["q"][6] == 0.3 for s in data["solutions"])
    code, out, err = solve(capsys, monkeypatch, "generated/panda.py", "--matrix", *matrix,
                           "--lock", "panda_joint7=0.3", "--lock", "panda_joint6=1", "--all")
    assert code == 2 and "--lock: --all holds one joint" in err
