"""Nothing lost: failed builds, interrupted writes, concurrent builds and
hand-edited generated modules."""
from __future__ import annotations

import concurrent.futures
import os
import shutil
from pathlib import Path

import pytest

import ikgen
from ikgen import api
from ikgen.codegen import write as write_mod
from ikgen.errors import CodegenError, DescriptionError, StaleGeneratedError
from tests.helpers import ROOT, run_cli


@pytest.fixture
def project(tmp_path):
    """A copy of robots/ and generated/ (planar2r and ur5) in a tmp project."""
    (tmp_path / "robots").mkdir()
    (tmp_path / "generated").mkdir()
    for name in ("planar2r.yaml", "ur5.yaml"):
        shutil.copy(ROOT / "robots" / name, tmp_path / "robots" / name)
    for name in ("planar2r.py", "ur5.py"):
        shutil.copy(ROOT / "generated" / name, tmp_path / "generated" / name)
    return tmp_path


def snapshot(folder: Path):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _change_planar(project):
    """Change planar2r so that a build would really rewrite its module."""
    path = project / "robots" / "planar2r.yaml"
    path.write_text(path.read_text().replace("{L1: 1.0, L2: 1.0}", "{L1: 1.5, L2: 1.0}"))


def test_failed_build_leaves_generated_files_identical(project, monkeypatch):
    _change_planar(project)
    bad = project / "robots" / "broken.yaml"
    bad.write_text("name: broken\njoints: [a]\nfk: {x: sinh(a)}\n")
    before = snapshot(project / "generated")
    monkeypatch.chdir(project)
    # the bad file last: planar2r (changed) and ur5 are rendered first, and must not be written
    with pytest.raises(DescriptionError, match="sinh"):
        ikgen.build(["robots/planar2r.yaml", "robots/ur5.yaml", "robots/broken.yaml"], out_dir="generated")
    assert snapshot(project / "generated") == before
    proc = run_cli("build", "robots/planar2r.yaml", "robots/ur5.yaml", "robots/broken.yaml", cwd=project)
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, proc.stderr
    assert snapshot(project / "generated") == before
    # and the same build without the bad file does change planar2r: the check above was meaningful
    ikgen.build(["robots/planar2r.yaml", "robots/ur5.yaml"], out_dir="generated")
    after = snapshot(project / "generated")
    assert after["planar2r.py"] != before["planar2r.py"] and after["ur5.py"] == before["ur5.py"]


@pytest.mark.parametrize("where", ["replace", "fsync", "write"])
@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), KeyboardInterrupt()])
def test_interrupted_write_keeps_previous_file(tmp_path, monkeypatch, where, error):
    path = tmp_path / "robot.py"
    path.write_bytes(b"previous contents\n")

    def boom(*args, **kwargs):
        raise error

    if where == "replace":
        monkeypatch.setattr(os, "replace", boom)
    elif where == "fsync":
        monkeypatch.setattr(os, "fsync", boom)
    else:  # the data write itself fails half way: the temp file holds part of the text
        real_fdopen = os.fdopen

        class HalfWriter:
            def __init__(self, fh):
                self.fh = fh

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                self.fh.close()

            def write(self, data):
                self.fh.write(data[: len(data) // 2])
                raise error

            def __getattr__(self, name):
                return getattr(self.fh, name)

        monkeypatch.setattr(os, "fdopen", lambda fd, mode: HalfWriter(real_fdopen(fd, mode)))
    expected = CodegenError if isinstance(error, OSError) else KeyboardInterrupt
    with pytest.raises(expected) as info:
        write_mod.write_if_changed(str(path), "new contents\n" * 1000)
    if expected is CodegenError:
        assert str(info.value).startswith(f"{path}: cannot write: No space left on device")
    monkeypatch.undo()
    assert path.read_bytes() == b"previous contents\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.py"]  # no .ikgen-*.tmp left behind


def test_write_if_changed_is_atomic_and_idempotent(tmp_path):
    path = tmp_path / "m.py"
    assert write_mod.write_if_changed(str(path), "a = 1\n") is True
    mtime = path.stat().st_mtime_ns
    assert write_mod.write_if_changed(str(path), "a = 1\n") is False
    assert path.stat().st_mtime_ns == mtime
    assert write_mod.write_if_changed(str(path), "a = 2\n") is True
    assert path.read_text() == "a = 2\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.py"]


def test_two_builds_at_once_leave_one_valid_file(project):
    _change_planar(project)  # both builds really write (the copied module is now stale)
    target = project / "generated" / "planar2r.py"
    for _ in range(2):
        target.unlink(missing_ok=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            procs = list(pool.map(lambda _: run_cli("build", "robots/planar2r.yaml", "--quiet", cwd=project),
                                  range(2)))
        for proc in procs:
            assert proc.returncode == 0, proc.stderr
        assert sorted(p.name for p in (project / "generated").iterdir()) == ["planar2r.py", "ur5.py"]
        text = target.read_text()
        assert text == api.render(str(project / "robots" / "planar2r.yaml"), str(project / "generated"))[1]
        proc = run_cli("check", "robots/planar2r.yaml", cwd=project)
        assert proc.returncode == 0, proc.stdout + proc.stderr


def _hand_edit(path: Path):
    text = path.read_text()
    assert "mu_out[0] = " in text
    path.write_text(text.replace("mu_out[0] = ", "mu_out[0] = 1.0001 * ", 1))


def test_hand_edited_module_detected_by_check(project):
    _hand_edit(project / "generated" / "planar2r.py")
    proc = run_cli("check", cwd=project)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert proc.stdout.splitlines() == [
        "generated/planar2r.py: was edited by hand (file-sha256 mismatch); run: ikgen build robots/planar2r.yaml"]
    assert proc.stderr == ""
    proc = run_cli("check", "--rebuild", cwd=project)
    assert proc.returncode == 1 and "generated/planar2r.py" in proc.stdout


def test_hand_edited_module_refused_on_import(project):
    path = project / "generated" / "planar2r.py"
    assert api.import_generated(path).robot.name == "planar2r"  # the intact copy loads
    _hand_edit(path)
    with pytest.raises(StaleGeneratedError, match="was edited by hand"):
        api.import_generated(path)
    with pytest.raises(StaleGeneratedError, match="was edited by hand"):
        ikgen.load(str(path))


def test_hand_edited_cache_entry_is_regenerated_by_load(tmp_path, monkeypatch):
    """load(robot.yaml) generates into the cache dir; if that cached module is damaged, load
    regenerates it from the robot file (the cache is ikgen's own) and never runs the edited code."""
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(tmp_path / "cache"))
    robot = ikgen.load(str(ROOT / "robots" / "planar2r.yaml"))
    cached = [p for p in (tmp_path / "cache").iterdir() if p.suffix == ".py"]
    assert len(cached) == 1 and robot.name == "planar2r"
    original = cached[0].read_bytes()
    _hand_edit(cached[0])
    again = ikgen.load(str(ROOT / "robots" / "planar2r.yaml"))
    assert cached[0].read_bytes() == original
    assert again.fk([0.0, 0.0]).tolist() == [2.0, 0.0]


def _utils_robot(project):
    text = (project / "robots" / "planar2r.yaml").read_text()
    assert "name: planar2r" in text
    (project / "robots" / "utils.yaml").write_text(text.replace("name: planar2r", "name: utils"))
    return project / "robots" / "utils.yaml"


HAND_WRITTEN = "def helper():\n    return 42\n"


@pytest.mark.parametrize("content", [HAND_WRITTEN, b"\xff\xfe not text\n", "", "x = 1\n# format: 1\n"])
def test_build_never_overwrites_a_file_it_did_not_generate(project, content):
    """A file without ikgen's header in the output folder is never replaced, and a build that
    would replace one writes nothing at all, through the API and the CLI (exit 2, one line)."""
    robot = _utils_robot(project)
    _change_planar(project)
    utils = project / "generated" / "utils.py"
    utils.write_bytes(content if isinstance(content, bytes) else content.encode())
    before = snapshot(project / "generated")
    with pytest.raises(CodegenError, match="was not generated by ikgen") as caught:
        ikgen.build([str(project / "robots" / "planar2r.yaml"), str(robot)], out_dir=str(project / "generated"))
    assert "\n" not in str(caught.value) and str(utils) in str(caught.value)
    assert snapshot(project / "generated") == before
    proc = run_cli("build", "robots/planar2r.yaml", "robots/utils.yaml", cwd=project)
    assert proc.returncode == 2 and proc.stdout == "", proc.stdout + proc.stderr
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith(
        "ikgen: error: generated/utils.py: exists and was not generated by ikgen"), proc.stderr
    assert snapshot(project / "generated") == before


def test_build_refuses_a_folder_in_place_of_its_module(project):
    robot = _utils_robot(project)
    (project / "generated" / "utils.py").mkdir()
    with pytest.raises(CodegenError, match="not a regular file"):
        ikgen.build([str(robot)], out_dir=str(project / "generated"))


def test_build_replaces_generated_files_even_when_edited_by_hand(project):
    """The ikgen header is the proof of ownership: an edited or damaged generated module (what
    check tells the user to rebuild) is regenerated."""
    robot = _utils_robot(project)
    [first] = ikgen.build([str(robot)], out_dir=str(project / "generated"))
    original = Path(first.output).read_text()
    for edited in (original.replace("mu_out[0] = ", "mu_out[0] = 2 * ", 1), "EDITED = 1\n" + original,
                   original.replace("# format: 2 |", "# format: 1 |", 1)):
        Path(first.output).write_text(edited)
        [again] = ikgen.build([str(robot)], out_dir=str(project / "generated"))
        assert again.changed and Path(first.output).read_text() == original


@pytest.mark.parametrize("name", ['"utils\\n"', '"a/b"', '"__init__"', '"x.y"'])
def test_a_robot_name_cannot_escape_or_corrupt_the_output_folder(project, name, monkeypatch):
    """Whichever layer refuses it (the reader or the writer), a name that is not a plain module
    name writes nothing, in the output folder or the cache."""
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(project / "cache"))
    text = (project / "robots" / "planar2r.yaml").read_text().replace("name: planar2r", f"name: {name}")
    (project / "robots" / "odd.yaml").write_text(text)
    before = snapshot(project / "generated")
    with pytest.raises(ikgen.IkgenError) as caught:
        ikgen.build([str(project / "robots" / "odd.yaml")], out_dir=str(project / "generated"))
    assert "\n" not in str(caught.value)
    with pytest.raises(ikgen.IkgenError):
        api.cached_module(str(project / "robots" / "odd.yaml"))
    assert snapshot(project / "generated") == before
    assert set(os.listdir(project)) <= {"cache", "generated", "robots"}
    assert not list((project / "cache").glob("*.py"))


def test_a_fifo_in_place_of_a_generated_module_is_refused_without_blocking(project):
    fifo = project / "generated" / "planar2r.py"
    fifo.unlink()
    os.mkfifo(fifo)
    with pytest.raises(ikgen.IkgenError, match="not a regular file") as caught:
        ikgen.load(str(fifo))
    assert "\n" not in str(caught.value)
    proc = run_cli("check", "robots/planar2r.yaml", cwd=project, timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "not a regular file" in proc.stderr
    with pytest.raises(CodegenError, match="not a regular file"):
        ikgen.build([str(project / "robots" / "planar2r.yaml")], out_dir=str(project / "generated"))
