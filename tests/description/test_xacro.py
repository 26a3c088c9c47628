"""xacro files, opt-in: refused without --allow-xacro, rendered in a child process with their
arguments when allowed (macros, properties and args expanded by the real xacro package), and the
rendered URDF read by the normal parser; the chain is checked against the numbers the xacro
file's own expressions give."""
from __future__ import annotations

import math
import os

import pytest

pytest.importorskip("xacro")

import ikgen  # noqa: E402
from ikgen.errors import DescriptionError, IkgenError  # noqa: E402
from tests.helpers import ROOT, assert_one_line_error, run_cli  # noqa: E402

ARM = ROOT / "tests" / "description" / "xacro_files" / "arm.urdf.xacro"


def test_refused_without_the_flag_and_nothing_runs(tmp_path, monkeypatch):
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(tmp_path / "cache"))
    with pytest.raises(DescriptionError, match="runs the Python expressions in it.*--allow-xacro"):
        ikgen.read_spec(ARM)
    assert not (tmp_path / "cache").exists()


@pytest.mark.parametrize("length", [None, "0.25"])
def test_macros_properties_and_args_are_expanded(tmp_path, monkeypatch, length):
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(tmp_path / "cache"))
    args = [f"length:={length}"] if length else []
    spec = ikgen.read_spec(ARM, allow_xacro=True, xacro_args=args)
    L = float(length or 0.5)   # the file's default: <xacro:arg name="length" default="0.5"/>
    assert [j.name for j in spec.joints] == ["joint1", "joint2", "joint3"]   # three macro calls
    for i, link in enumerate(spec.chain, start=1):
        assert link.origin.xyz == (L * i, 0.0, 0.1)                      # ${L * i}
        assert link.origin.rpy == ((0, "pi/2", 0) if i % 2 else (0, 0, 0))  # ${lim if i % 2 else 0}
    assert all(j.lower == -math.pi / 2 and j.upper == math.pi / 2 for j in spec.joints)
    rendered = os.listdir(tmp_path / "cache" / "xacro")
    assert len(rendered) == 1 and rendered[0].endswith(".urdf")


def test_bad_arguments_and_failing_files_give_one_line(tmp_path, monkeypatch):
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(tmp_path / "cache"))
    with pytest.raises(DescriptionError, match=r"--xacro-arg: 'length=1': expected name:=value"):
        ikgen.read_spec(ARM, allow_xacro=True, xacro_args=["length=1"])
    broken = tmp_path / "broken.urdf.xacro"
    broken.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="b">'
                      '<xacro:property name="x" value="${undefined_name + 1}"/><link name="${x}"/></robot>')
    with pytest.raises(DescriptionError) as info:
        ikgen.read_spec(broken, allow_xacro=True)
    assert "xacro failed:" in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(IkgenError, match="allow_xacro: expected True or False"):
        ikgen.read_spec(ARM, allow_xacro="yes")


def test_output_is_capped_while_rendering(tmp_path, monkeypatch):
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(tmp_path / "cache"))
    bomb = tmp_path / "bomb.urdf.xacro"
    bomb.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="b"><link name="${\'x\' * 10**6}"/>'
                    '</robot>')
    with pytest.raises(DescriptionError, match="xacro rendered more than"):
        ikgen.read_spec(bomb, allow_xacro=True)


@pytest.mark.slow
def test_cli_refuses_without_flag_and_builds_with_it(tmp_path):
    out = tmp_path / "out"
    env = {"IKGEN_CACHE_DIR": str(tmp_path / "cache")}
    assert_one_line_error(run_cli("build", ARM, "--out", out, env=env), contains=("--allow-xacro",))
    assert_one_line_error(run_cli("build", ARM, "--xacro-arg", "length:=1", "--out", out, env=env),
                          contains=("given without --allow-xacro",))
    assert not out.exists()
    proc = run_cli("build", ARM, "--allow-xacro", "--xacro-arg", "length:=0.3", "--out", out, env=env)
    assert proc.returncode == 0, proc.stderr
    assert (out / "xarm.py").exists()
    help_text = run_cli("build", "--help").stdout
    assert "RUNS THE PYTHON CODE" in help_text


@pytest.mark.slow
def test_every_command_that_reads_a_robot_file_takes_the_opt_in(tmp_path):
    env = {"IKGEN_CACHE_DIR": str(tmp_path / "cache")}
    for command in ("solve", "plot", "workspace", "reach", "dataset", "compile"):
        help_text = run_cli(command, "--help").stdout
        assert "--allow-xacro" in help_text and "RUNS THE PYTHON CODE" in help_text, command
    solve = ("solve", ARM, "--target", "0.4", "0.3", "0.1", "--json")
    assert_one_line_error(run_cli(*solve, env=env), contains=("--allow-xacro",))
    assert not (tmp_path / "cache" / "xacro").exists()
    proc = run_cli(*solve, "--allow-xacro", "--xacro-arg", "length:=0.3", env=env)
    assert proc.returncode in (0, 1), proc.stderr  # the target may be out of reach: no bad-input exit
    assert '"q"' in proc.stdout
