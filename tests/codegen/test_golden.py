"""generated/ is the golden set: it must equal what robots/ generates, byte for byte, and
ikgen check must notice any drift. (Numeric correctness lives in test_kernels.py.)"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numba
import sympy

import ikgen
from tests.helpers import ROOT, run_cli


def test_committed_generated_folder_is_up_to_date():
    problems = ikgen.check(out_dir=os.path.join(ROOT, "generated"), robots_dir=os.path.join(ROOT, "robots"),
                           rebuild=True)
    assert problems == [], (
        "generated/ differs from what robots/ generates with sympy %s, numba %s; run `ikgen build robots/*` "
        "(if only your sympy version differs, the pinned range in pyproject.toml is what CI uses):\n%s"
        % (sympy.__version__, numba.__version__, "\n".join(problems)))


def test_cli_check_passes_on_the_repository():
    proc = run_cli("check")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def _render_in_fresh_process(path, seed):
    code = ("import sys; from ikgen.api import render; "
            f"sys.stdout.write(render({path!r}, 'generated')[1])")
    env = dict(os.environ, PYTHONHASHSEED=str(seed), PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                          check=True).stdout


def test_building_twice_gives_identical_bytes_whatever_the_hash_seed():
    for path in ("robots/planar2r.yaml", "robots/ur5.yaml"):
        first = _render_in_fresh_process(path, 1)
        assert first == _render_in_fresh_process(path, 2)
        with open(os.path.join(ROOT, "generated", os.path.basename(path).replace(".yaml", ".py"))) as fh:
            assert fh.read() == first


def _project(tmp_path):
    (tmp_path / "robots").mkdir()
    shutil.copy(os.path.join(ROOT, "robots", "planar2r.yaml"), tmp_path / "robots" / "planar2r.yaml")
    return tmp_path


def test_check_names_a_stale_file_after_the_robot_changes(tmp_path):
    project = _project(tmp_path)
    assert run_cli("build", "robots/planar2r.yaml", cwd=project).returncode == 0
    assert run_cli("check", cwd=project).returncode == 0
    robot = project / "robots" / "planar2r.yaml"
    robot.write_text(robot.read_text().replace("L1: 1.0", "L1: 1.5"))
    proc = run_cli("check", cwd=project)
    assert proc.returncode == 1
    assert "generated/planar2r.py" in proc.stdout and "stale" in proc.stdout


def test_check_and_load_catch_a_hand_edited_file(tmp_path):
    project = _project(tmp_path)
    assert run_cli("build", "robots/planar2r.yaml", cwd=project).returncode == 0
    module = project / "generated" / "planar2r.py"
    module.write_text(module.read_text().replace("math.cos(q0)", "math.cos(q0 + 0.1)", 1))
    proc = run_cli("check", cwd=project)
    assert proc.returncode == 1 and "edited by hand" in proc.stdout
    try:
        ikgen.load(str(module))
    except ikgen.StaleGeneratedError as exc:
        assert "edited by hand" in str(exc)
    else:
        raise AssertionError("a hand-edited module was loaded")


def test_check_reports_a_missing_and_an_orphan_module(tmp_path):
    project = _project(tmp_path)
    (project / "generated").mkdir()
    (project / "generated" / "old_robot.py").write_text("# nothing\n")
    proc = run_cli("check", cwd=project)
    assert proc.returncode == 1
    assert "generated/planar2r.py: missing" in proc.stdout
    assert "generated/old_robot.py" in proc.stdout


def test_generated_module_is_marked_and_imports_no_sympy():
    with open(os.path.join(ROOT, "generated", "ur5.py")) as fh:
        text = fh.read()
    assert "DO NOT EDIT BY HAND" in text.splitlines()[1]
    assert "Regenerate: ikgen build robots/ur5.yaml" in text
    code = ("import sys; from generated import ur5; import numpy as np; "
            "T = np.empty((4, 4)); ur5.fk(np.zeros(6), T); "
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_importing_a_hand_edited_module_directly_fails_with_one_clear_error(tmp_path):
    package = tmp_path / "generated"
    package.mkdir()
    (package / "__init__.py").write_text("")
    text = open(os.path.join(ROOT, "generated", "planar2r.py")).read()
    (package / "planar2r.py").write_text(text.replace("mu_out[0] = ", "mu_out[0] = 1.01 * ", 1))
    proc = subprocess.run([sys.executable, "-c", "from generated import planar2r"], cwd=tmp_path,
                          env=dict(os.environ, PYTHONPATH=str(tmp_path) + os.pathsep + ROOT),
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "StaleGeneratedError" in proc.stderr and "was edited by hand" in proc.stderr
