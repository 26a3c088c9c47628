"""ikgen solve takes numbers in the robot-file expression grammar (evaluated without running
code), builds its IKOptions from the flags, and reports a bad value in one line naming the flag."""
from __future__ import annotations

import json
import math

import pytest

from ikgen import cli
from tests.helpers import ROOT


def solve(capsys, monkeypatch, *args):
    monkeypatch.chdir(ROOT)
    code = cli.main(["solve", *args])
    out, err = capsys.readouterr()
    return code, out, err


def test_expressions_give_the_same_answer_as_their_values(capsys, monkeypatch, planar2r):
    code, out, err = solve(capsys, monkeypatch, "generated/planar2r.py", "--target", "1", "1", "--guess", "pi/3",
                           "pi/3", "--method", "newton", "--json")
    assert code == 0, err
    expected = planar2r.ik([1.0, 1.0], q0=[math.pi / 3, math.pi / 3], method="newton")
    assert json.loads(out)["q"] == expected.q.tolist()


def test_a_negative_expression_is_a_value_not_an_option(capsys, monkeypatch, planar2r):
    code, out, err = solve(capsys, monkeypatch, "generated/planar2r.py", "--target", "-1e-3", "sqrt(2)",
                           "--guess", "-pi/3", "(pi/2)", "--json")
    assert code == 0, err
    expected = planar2r.ik([-1e-3, math.sqrt(2)], q0=[-math.pi / 3, math.pi / 2])
    assert json.loads(out)["q"] == expected.q.tolist()


def test_pose_flags_take_expressions(capsys, monkeypatch, ur5):
    from ikgen.runtime.targets import pose

    code, out, err = solve(capsys, monkeypatch, "generated/ur5.py", "--target", "0.3", "0.2", "0.4",
                           "--rpy", "0", "pi/2", "-pi/4", "--json")
    assert code == 0, err
    expected = ur5.ik(pose([0.3, 0.2, 0.4], rpy=[0, math.pi / 2, -math.pi / 4]))
    assert json.loads(out)["q"] == expected.q.tolist()


@pytest.mark.parametrize("flag,value", [("--guess", "foo"), ("--guess", "__import__('os')"), ("--target", "1/0"),
                                        ("--tol", "2**100"), ("--timeout", "open"), ("--target", "lambda: 1")])
def test_a_bad_expression_is_one_line_naming_the_flag(capsys, monkeypatch, flag, value):
    args = {"--target": ["1", "1"], "--guess": ["0.5", "0.5"]}
    args[flag] = ([value, "1"] if flag in args else [value])
    flat = ["robots/planar2r.yaml"] + [word for name, values in args.items() for word in (name, *values)]
    code, out, err = solve(capsys, monkeypatch, *flat)
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"ikgen: error: argument {flag}: invalid float value: "), lines[0]


def test_help_shows_the_lectures_guess_as_an_expression(capsys):
    assert cli.main(["solve", "--help"]) == 0
    assert "--guess pi/3 pi/3" in capsys.readouterr().out
    assert cli.main(["--help"]) == 0
    assert "--guess pi/3 pi/3" in capsys.readouterr().out


def test_options_from_flags():
    from ikgen.cli.solve import options_from_args
    from ikgen.runtime.options import IKOptions

    args = cli.parser().parse_args(["solve", "x.yaml", "--target", "1", "--method", "newton", "--tol", "1e-6",
                                    "--max-iter", "7", "--restarts", "2", "--seed", "5", "--timeout", "1/2",
                                    "--no-start-table", "--no-closed-form"])
    assert options_from_args(args, history=True) == IKOptions(
        method="newton", tol=1e-6, max_iter=7, max_restarts=2, seed=5, timeout=0.5, start_table=False,
        closed_form=False, history=True)
