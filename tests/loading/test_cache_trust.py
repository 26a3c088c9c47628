"""The cache imports only what this user wrote and nobody else can write: the cache folder, its
modules and numba's files next to them, and the compiled twins with their meta.json. Each refusal
is one line that says how to fix it; a damaged entry is regenerated or refused, never imported."""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

import ikgen
from ikgen import api
from ikgen.errors import IkgenError
from ikgen.generated_format import make_file, parse_header
from ikgen.runtime import twin
from tests.helpers import GENERATED, ROBOTS

PLANAR = str(ROBOTS / "planar2r.yaml")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("IKGEN_CACHE_DIR", str(folder))
    return folder


def _one_line(exc_info, *parts):
    message = str(exc_info.value)
    assert "\n" not in message, message
    for part in parts:
        assert part in message, message
    return message


def _imported(path) -> bool:
    return any(getattr(m, "__file__", None) == os.path.abspath(path) for m in list(sys.modules.values()))


def test_a_new_cache_folder_is_private_whatever_the_umask(cache):
    old = os.umask(0o002)
    try:
        entry = Path(api.cached_module(PLANAR))
    finally:
        os.umask(old)
    for path in (cache, cache / "__pycache__", entry):
        assert path.stat().st_mode & 0o022 == 0, path
    assert ikgen.load(PLANAR).name == "planar2r"


@pytest.mark.parametrize("which", ["folder", "module", "pycache"])
def test_a_cache_others_can_write_is_refused_with_the_chmod_that_fixes_it(cache, which):
    entry = Path(api.cached_module(PLANAR))
    target = {"folder": cache, "module": entry, "pycache": cache / "__pycache__"}[which]
    target.chmod(target.stat().st_mode | 0o002)
    with pytest.raises(IkgenError) as caught:
        ikgen.load(PLANAR)
    _one_line(caught, str(target), "other users", f"chmod go-w {target}")
    assert not _imported(entry)
    target.chmod(target.stat().st_mode & ~0o022)
    assert ikgen.load(PLANAR).name == "planar2r"


def test_numba_files_others_can_write_are_refused(cache):
    entry = Path(api.cached_module(PLANAR))
    stray = cache / "__pycache__" / (entry.stem + ".fk-48.py311.nbi")
    stray.write_bytes(b"")
    stray.chmod(0o666)
    with pytest.raises(IkgenError) as caught:
        ikgen.load(PLANAR)
    _one_line(caught, str(stray), f"chmod go-w {stray}")


def test_a_cache_of_another_user_is_refused(cache, monkeypatch):
    entry = Path(api.cached_module(PLANAR))
    monkeypatch.setattr(os, "getuid", lambda: os.stat(entry).st_uid + 1)
    with pytest.raises(IkgenError) as caught:
        ikgen.load(PLANAR)
    _one_line(caught, str(cache), "belongs to another user", "IKGEN_CACHE_DIR")
    assert not _imported(entry)


def test_a_cache_entry_of_another_robot_or_runtime_is_regenerated(cache):
    """An intact module at the cache path whose header names another spec or runtime (copied or
    moved there) is regenerated, never imported."""
    entry = Path(api.cached_module(PLANAR))
    original = entry.read_text()
    header = parse_header(original)
    body = original.split("\n", 7)[7]
    entry.write_text(make_file(body, header.source_label, "0" * 64, header.runtime_sha256))
    assert api.cached_module(PLANAR) == str(entry) and entry.read_text() == original


# -- compiled twins: folder, meta.json and extension ------------------------------------------------
@pytest.fixture
def fake_twin(cache):
    """A twin folder for generated/planar2r.py holding a valid meta.json and no extension."""
    from ikgen.twin_build import twin_meta

    module_path = str(GENERATED / "planar2r.py")
    _, header = api.read_generated(module_path)
    folder = Path(twin.twin_dir(module_path, header))
    folder.mkdir(parents=True)
    meta = twin_meta(api.import_generated(module_path), module_path, header)
    (folder / twin.META).write_text(json.dumps(meta))
    return module_path, folder, meta


def test_a_twin_with_valid_meta_but_no_extension_is_a_one_line_error(fake_twin):
    path, folder, _ = fake_twin
    with pytest.raises(IkgenError) as caught:
        twin.load_twin(path, compile_missing=False)
    _one_line(caught, "the compiled twin is incomplete", "delete the folder")


@pytest.mark.parametrize("damage", ["truncated", "list", "format", "missing key", "wrong type", "wrong array",
                                    "not utf-8", "nan"])
def test_a_damaged_twin_meta_is_a_one_line_error(fake_twin, damage):
    path, folder, meta = fake_twin
    text = json.dumps(meta)
    broken = dict(meta)
    if damage == "truncated":
        data = text[: len(text) // 2]
    elif damage == "list":
        data = "[]"
    elif damage == "format":
        data = '{"format": "x"}'
    elif damage == "not utf-8":
        data = b"\xff\xfe"
    elif damage == "nan":
        data = text.replace('"DOF": 2', '"DOF": NaN')
    else:
        if damage == "missing key":
            del broken["DOF"]
        elif damage == "wrong type":
            broken["JOINT_NAMES"] = 7
        else:
            broken["Q_LOWER"] = ["a", None]
        data = json.dumps(broken)
    (folder / twin.META).write_bytes(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(IkgenError) as caught:
        twin.load_twin(path, compile_missing=False)
    _one_line(caught, str(folder), "delete the folder", "ikgen compile")


@pytest.mark.parametrize("which", ["compiled", "folder", "meta"])
def test_a_twin_others_can_write_or_another_user_owns_is_refused(fake_twin, cache, which, monkeypatch):
    path, folder, _ = fake_twin
    target = {"compiled": folder.parent, "folder": folder, "meta": folder / twin.META}[which]
    target.chmod(target.stat().st_mode | 0o020)
    with pytest.raises(IkgenError) as caught:
        twin.load_twin(path, compile_missing=False)
    _one_line(caught, str(target), f"chmod go-w {target}")
    target.chmod(target.stat().st_mode & ~0o022)
    monkeypatch.setattr(os, "getuid", lambda: os.stat(target).st_uid + 1)
    with pytest.raises(IkgenError) as caught:
        twin.load_twin(path, compile_missing=False)
    _one_line(caught, "belongs to another user")


def test_the_cli_refuses_a_cache_others_can_write_in_one_line_exit_2(cache):
    from tests.helpers import run_cli

    cache.mkdir()
    cache.chmod(0o777)
    proc = run_cli("solve", PLANAR, "--target", "1", "1", env={"IKGEN_CACHE_DIR": str(cache)})
    assert proc.returncode == 2 and proc.stdout == "", proc.stdout + proc.stderr
    assert proc.stderr == f"ikgen: error: {cache}: can be written by other users, so ikgen imports nothing from " \
                          f"it; run: chmod go-w {cache}\n"


def test_a_cache_entry_loaded_by_its_path_is_checked_too(cache):
    entry = Path(api.cached_module(PLANAR))
    entry.chmod(0o666)
    with pytest.raises(IkgenError, match="chmod go-w"):
        ikgen.load(str(entry))
