"""generated/ is the golden set: it must equal what robots/ generates, byte for byte, and
ikgen check must notice any drift. (Numeric correctness lives in test_kernels.py.)"""
from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys

import numba
import pytest
import sympy

import ikgen
from ikgen import api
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


@pytest.mark.slow  # renders in fresh processes
def test_building_twice_gives_identical_bytes_whatever_the_hash_seed():
    for path in ("robots/planar2r.yaml", "robots/ur5.yaml"):
        first = _render_in_fresh_process(path, 1)
        assert first == _render_in_fresh_process(path, 2)
        with open(os.path.join(ROOT, "generated", os.path.basename(path).replace(".yaml", ".py"))) as fh:
            assert fh.read() == first


def _project(tmp_path):
    (tmp_path / "robots").mkdir(parents=True)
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
    text = module.read_text()
    edited = text.replace("math.cos(q0)", "math.cos(q0 + 0.1)", 1)
    assert edited != text  # the edit took
    module.write_text(edited)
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
                          env=dict(os.environ, PYTHONPATH=str(tmp_path) + os.pathsep + str(ROOT)),
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "StaleGeneratedError" in proc.stderr and "was edited by hand" in proc.stderr


# -- what the generated bytes depend on ------------------------------------------------------------
def _copy_package(tmp_path):
    """A copy of the ikgen package under tmp_path (the root to put on PYTHONPATH)."""
    root = tmp_path / "copy"
    shutil.copytree(os.path.join(ROOT, "ikgen"), root / "ikgen", ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _first_jitted_runtime_module(root):
    from ikgen.code_hash import jitted_runtime_modules

    runtime = root / "ikgen" / "runtime"
    paths = sorted(str(p) for p in runtime.glob("*.py"))
    return next(p for p in jitted_runtime_modules(paths) if "njit" in open(p).read())


def _docstring_nodes(tree):
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef)) and ast.get_docstring(node) is not None:
            yield node.body[0].value


def _edit_comments_and_docstrings(path):
    """Add a comment line above the first function and words to the first two docstrings."""
    text = open(path).read()
    lines = text.split("\n")
    for doc in sorted(list(_docstring_nodes(ast.parse(text)))[:2], key=lambda n: -n.lineno):
        row, col = doc.lineno - 1, doc.col_offset
        quote = 3 if lines[row][col:col + 3] in ('"""', "'''") else 1
        lines[row] = lines[row][:col + quote] + "Edited words. " + lines[row][col + quote:]
    first_def = next(i for i, line in enumerate(lines) if line.startswith(("def ", "@")))
    lines.insert(first_def, "# a comment line that changes no code")
    edited = "\n".join(lines)
    assert edited != text
    open(path, "w").write(edited)


def _change_a_jitted_constant(path):
    """Add 1 to the first number literal inside a numba.njit-decorated function."""
    text = open(path).read()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef) and any("njit" in ast.unparse(d) for d in node.decorator_list):
            numbers = [c for c in ast.walk(node) if isinstance(c, ast.Constant) and type(c.value) in (int, float)]
            if numbers:
                break
    else:
        raise AssertionError(f"{path}: no jitted function with a number literal")
    const, lines = numbers[0], text.split("\n")
    row = const.lineno - 1
    lines[row] = lines[row][:const.col_offset] + repr(const.value + 1) + lines[row][const.end_col_offset:]
    open(path, "w").write("\n".join(lines))


def _run_with(root, project, *args):
    """python ARGS in ``project`` (whose folder comes first on sys.path) with the ikgen at ``root``."""
    env = dict(os.environ, PYTHONPATH=str(root), IKGEN_CACHE_DIR=str(project / "cache"))
    return subprocess.run([sys.executable, *args], cwd=project, env=env, capture_output=True, text=True)


def _render_with(root, project):
    proc = _run_with(root, project, "-c", "import sys, ikgen; from ikgen.api import render; "
                     f"assert ikgen.__file__.startswith({str(root)!r}), ikgen.__file__; "
                     "sys.stdout.write(render('robots/planar2r.yaml', 'generated')[1])")
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_comment_and_docstring_edits_leave_generated_bytes_alone_but_jitted_code_edits_do_not(tmp_path):
    root = _copy_package(tmp_path)
    project = _project(tmp_path / "project")
    (project / "generated").mkdir()
    shutil.copy(os.path.join(ROOT, "generated", "planar2r.py"), project / "generated" / "planar2r.py")
    committed = (project / "generated" / "planar2r.py").read_text()
    runtime_module = _first_jitted_runtime_module(root)
    _edit_comments_and_docstrings(root / "ikgen" / "codegen" / "kernels.py")
    _edit_comments_and_docstrings(runtime_module)
    assert _render_with(root, project) == committed
    proc = _run_with(root, project, "-m", "ikgen", "check")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    _change_a_jitted_constant(runtime_module)
    assert _render_with(root, project) != committed
    proc = _run_with(root, project, "-m", "ikgen", "check")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert proc.stdout.splitlines() == ["generated/planar2r.py: is stale: generated by another version of ikgen; "
                                        "run: ikgen build robots/planar2r.yaml"]


def _add_code(text, where):
    """The generated text with a line of code above, inside or below its header, at its end, or
    with a header field changed (the label, so the header's layout stays valid)."""
    lines = text.split("\n")
    if where == "end":
        return text + "EDITED = True\n"
    if where == "header field":
        lines[2:4] = [line.replace("planar2r.yaml", "planar2r.yml") for line in lines[2:4]]
    else:
        lines.insert({"above": 0, "inside": 3, "below": 7}[where], "EDITED = True")
    return "\n".join(lines)


@pytest.mark.parametrize("where", ["above", "inside", "header field", "below", "end"])
def test_code_added_above_inside_or_below_the_header_is_caught(tmp_path, where):
    project = _project(tmp_path)
    package = project / "generated"
    package.mkdir()
    (package / "__init__.py").write_text("")
    module = package / "planar2r.py"
    module.write_text(_add_code(open(os.path.join(ROOT, "generated", "planar2r.py")).read(), where))
    proc = run_cli("check", cwd=project)
    assert proc.returncode == 1 and len(proc.stdout.splitlines()) == 1, proc.stdout + proc.stderr
    assert proc.stdout.startswith("generated/planar2r.py: was edited by hand"), proc.stdout
    with pytest.raises(ikgen.StaleGeneratedError, match="was edited by hand") as caught:
        ikgen.load(str(module))
    assert "\n" not in str(caught.value)
    imported = subprocess.run([sys.executable, "-c", "from generated import planar2r"], cwd=project,
                              env=dict(os.environ, PYTHONPATH=str(project) + os.pathsep + str(ROOT)),
                              capture_output=True, text=True)
    last = imported.stderr.strip().splitlines()[-1]
    assert imported.returncode != 0 and last.startswith("ikgen.errors.StaleGeneratedError: ")
    assert "was edited by hand" in last and "regenerate it: ikgen build robots/planar2r.yaml" in last


def test_a_long_source_label_gives_a_loadable_module(tmp_path):
    project = _project(tmp_path)
    folder = project / "robots"
    for part in ("a" * 250, "b" * 250, "c" * 250, "d" * 250):
        folder = folder / part
    folder.mkdir(parents=True)
    robot = folder / "planar2r.yaml"
    shutil.copy(os.path.join(ROOT, "robots", "planar2r.yaml"), robot)
    [result] = ikgen.build([str(robot)], out_dir=str(project / "generated"))
    label = os.path.relpath(robot, project)
    assert len(label) > 1000
    module = api.import_generated(result.output)
    assert module.SOURCE == label and f"# Source: {label}\n" in open(result.output).read()
    assert module.robot.fk([0.0, 0.0]).tolist() == [2.0, 0.0]
    assert ikgen.check([str(robot)], out_dir=str(project / "generated")) == []


def test_a_1000_character_relative_path_builds_checks_and_imports_through_the_cli(tmp_path):
    project = _project(tmp_path)
    relative = os.path.join("robots", *(c * 250 for c in "abcd"), "planar2r.yaml")
    assert len(relative) > 1000
    os.makedirs(project / os.path.dirname(relative))
    shutil.move(project / "robots" / "planar2r.yaml", project / relative)
    package = project / "generated"
    package.mkdir()
    (package / "__init__.py").write_text("")
    built = run_cli("build", relative, "--quiet", cwd=project)
    assert built.returncode == 0 and built.stderr == "", built.stderr
    checked = run_cli("check", relative, cwd=project)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    imported = subprocess.run([sys.executable, "-c", "from generated import planar2r; print(planar2r.SOURCE)"],
                              cwd=project, env=dict(os.environ, PYTHONPATH=str(project) + os.pathsep + str(ROOT)),
                              capture_output=True, text=True)
    assert imported.returncode == 0 and imported.stdout.strip() == relative.replace(os.sep, "/"), imported.stderr
