"""Compiled twins (ikgen.runtime.twin, ikgen.twin_build): the same answers as the JIT modules, a start without numba,
checked raw kernels, a rebuilt robot picked up by a new process, clean errors."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from tests.helpers import ARM_YAML, GENERATED, ROOT, run_cli

# every test here compiles a C extension (numba.pycc) or starts a fresh process that compiles
pytestmark = pytest.mark.slow

import ikgen
from ikgen.runtime.twin import load_twin, twin_dir
from ikgen.errors import SolverInputError, StaleGeneratedError


# A new process: load the twin, solve, and report what it imported.
PROBE = """
import json, sys, time
t0 = time.perf_counter()
import numpy as np
sys.path.insert(0, {root!r})
import ikgen
robot = ikgen.load({path!r}, compiled=True)
target = np.array(json.loads(sys.argv[1]))
r = robot.ik(target)
t1 = time.perf_counter()
print(json.dumps({{"q": r.q.tolist(), "converged": r.converged, "iterations": r.iterations,
                  "fk0": robot.fk(np.zeros(robot.dof)).tolist(), "seconds": t1 - t0,
                  "numba": "numba" in sys.modules, "llvmlite": "llvmlite" in sys.modules,
                  "sympy": "sympy" in sys.modules}}))
"""


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ikgen-cache")
    previous = os.environ.get("IKGEN_CACHE_DIR")
    os.environ["IKGEN_CACHE_DIR"] = str(folder)
    yield folder
    if previous is None:
        del os.environ["IKGEN_CACHE_DIR"]
    else:
        os.environ["IKGEN_CACHE_DIR"] = previous


# generated/ur5.py (DH): the robot whose kernels, batch kernel included, other tests compile too
@pytest.fixture(scope="module")
def ur5_twin(cache):
    return load_twin(os.path.join(GENERATED, "ur5.py"))


@pytest.fixture(scope="module")
def ur5_jit():
    from generated import ur5

    return ur5.robot


def _probe(path, target, env=None):
    out = subprocess.run([sys.executable, "-c", PROBE.format(root=str(ROOT), path=str(path)), json.dumps(target)],
                         check=False, cwd=ROOT, env=dict(os.environ, **(env or {})), capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def _targets(robot, count, seed):
    rng = np.random.default_rng(seed)
    return [robot.fk(robot.random_q(rng)) for _ in range(count)]


def test_twin_gives_the_jit_answers(ur5_twin, ur5_jit):
    twin = ur5_twin.robot
    assert twin.dof == 6 and twin.task == "pose" and twin.joint_names == ur5_jit.joint_names
    np.testing.assert_array_equal(twin.lower, ur5_jit.lower)
    same = 0
    for T in _targets(ur5_jit, 100, 7):
        a, b = twin.ik(T), ur5_jit.ik(T)
        # generic x86-64 code against the JIT's host CPU: rounding may differ in the last bits, and
        # rarely that flips a restart decision; the answers must still be right
        same += (a.status, a.restarts, a.iterations) == (b.status, b.restarts, b.iterations)
        assert a.converged
        T_a = ur5_jit.fk(a.q)  # judged by the JIT module's FK, not by the twin's flag
        assert np.linalg.norm(T_a[:3, 3] - T[:3, 3]) < 1e-9
        from ikgen.runtime.lie import rotation_error

        assert rotation_error(T_a[:3, :3], T[:3, :3]) < 1e-9
    assert same >= 95


def test_twin_kernels_match_the_jit_kernels(ur5_twin, ur5_jit, rng):
    twin = ur5_twin.robot
    for _ in range(20):
        q = ur5_jit.random_q(rng)
        np.testing.assert_allclose(twin.fk(q), ur5_jit.fk(q), rtol=0, atol=1e-13)
        np.testing.assert_allclose(twin.jacobian(q), ur5_jit.jacobian(q), rtol=0, atol=1e-13)
        np.testing.assert_allclose(twin.points(q), ur5_jit.points(q), rtol=0, atol=1e-13)


def test_twin_facade_validates_like_the_jit_one(ur5_twin, ur5_jit):
    twin = ur5_twin.robot
    T = ur5_jit.fk(np.full(6, 0.2))
    assert twin.ik(T.tolist()).converged  # lists are converted
    assert twin.ik(np.asfortranarray(T)).converged  # any layout
    bad = T.copy()
    bad[0, 0] = np.nan
    for target, q0 in ((bad, None), (T[:3, :3], None), (T, [0.0] * 5), (T, [0, 0, 9.0, 0, 0, 0]),
                       ("pose", None), (T + 1j, None)):
        with pytest.raises(SolverInputError):
            twin.ik(target, q0=q0)
    with pytest.raises(SolverInputError):
        twin.fk([0.0, np.inf, 0, 0, 0, 0])
    with pytest.raises(SolverInputError):
        twin.ik_batch([T, bad])
    assert twin.ik(T[:3, 3].copy()).converged  # position only


def test_twin_raw_kernels_check_their_arguments(ur5_twin):
    q = np.zeros(6)
    T = np.empty((4, 4))
    ur5_twin.fk(q, T)
    ws = np.empty(ur5_twin.WORKSPACE_SIZE)
    params = np.concatenate([[1e-10, 0.1, 3.0, 0.0], np.ones(6)])
    iparams = np.array([1, 5000, 500, 0, 0, 50, 1], dtype=np.int64)
    hist = np.empty((0, 7))
    ur5_twin.solve_into(T, q, params, iparams, np.empty(6), ws, hist)
    assert ws[0] == 0.0  # converged
    wrong = [((q.tolist(), T), "fk"), ((q, T.astype(np.float32)), "fk"), ((q, np.asfortranarray(T)), "fk"),
             ((q[:5].copy(), T), "fk"), ((q, np.empty((3, 4))), "fk")]
    for args, name in wrong:
        with pytest.raises(TypeError, match=name):
            getattr(ur5_twin, name)(*args)
    with pytest.raises(TypeError, match="argument 4"):
        ur5_twin.solve_into(T, q, params, iparams.astype(np.int32), np.empty(6), ws, hist)
    with pytest.raises(TypeError, match="argument 1"):
        ur5_twin.solve_into(np.asfortranarray(T), q, params, iparams, np.empty(6), ws, hist)
    with pytest.raises(ValueError, match="wrong size"):  # sizes: the compiled entry point's own check
        ur5_twin.solve_into(T, q, params[:5].copy(), iparams, np.empty(6), ws, hist)


def test_twin_batch_path_and_all_use_the_generated_module(ur5_twin, ur5_jit):
    twin = ur5_twin.robot
    targets = np.array(_targets(ur5_jit, 40, 3))
    a, b = twin.ik_batch(targets, threads=1), ur5_jit.ik_batch(targets, threads=1)
    np.testing.assert_array_equal(a.status, b.status)
    np.testing.assert_array_equal(a.q, b.q)  # the same jitted batch code
    assert a.converged.all()
    path = twin.ik_path(targets[:5], q0=twin.ik(targets[0]).q)
    assert path.converged.all()
    assert len(twin.ik_all(targets[0], attempts=16)) >= 1


def test_new_process_starts_without_numba(ur5_twin, ur5_jit):
    T = ur5_jit.fk(np.array([0.3, -1.2, 1.1, 0.2, 0.9, -0.4]))
    out = _probe(os.path.join(GENERATED, "ur5.py"), T.tolist())
    assert out["converged"] and not out["numba"] and not out["llvmlite"] and not out["sympy"]
    T_out = ur5_jit.fk(np.array(out["q"]))
    assert np.abs(T_out - T).max() < 1e-9


def test_rebuilt_robot_gets_a_new_twin_in_a_new_process(cache, tmp_path):
    (tmp_path / "robots").mkdir()
    robot = tmp_path / "robots" / "arm.yaml"
    module = tmp_path / "generated" / "arm.py"
    env = {"PYTHONPATH": str(ROOT)}
    robot.write_text(ARM_YAML % "2.0")
    assert run_cli("build", "robots/arm.yaml", "--quiet", cwd=tmp_path).returncode == 0
    first_dir = twin_dir(module)
    done = run_cli("compile", str(module), cwd=tmp_path)
    assert done.returncode == 0 and "compiled in" in done.stdout, done.stderr
    assert "up to date" in run_cli("compile", str(module), cwd=tmp_path).stdout
    solved = run_cli("solve", str(module), "--target", "2", "1", "--guess", "0.3", "0.4", "--compiled", "--json",
                     cwd=tmp_path)
    assert solved.returncode == 0 and json.loads(solved.stdout)["converged"], solved.stderr
    first = _probe(module, [2.0, 1.0], env)
    assert first["fk0"] == [3.0, 0.0] and first["converged"] and not first["numba"]
    robot.write_text(ARM_YAML % "1.5")
    assert run_cli("build", "robots/arm.yaml", "--quiet", cwd=tmp_path).returncode == 0
    assert twin_dir(module) != first_dir
    second = _probe(module, [2.0, 1.0], env)  # compiles the new twin on first use
    assert second["fk0"] == [2.5, 0.0] and second["converged"]
    x = 1.5 * np.cos(second["q"][0]) + np.cos(second["q"][0] + second["q"][1])
    y = 1.5 * np.sin(second["q"][0]) + np.sin(second["q"][0] + second["q"][1])
    assert abs(x - 2.0) < 1e-9 and abs(y - 1.0) < 1e-9  # the new link length, derived by hand
    assert len([p for p in (cache / "compiled").iterdir() if p.name.startswith("arm_")]) == 2


def test_edited_module_and_missing_compiler_are_one_line_errors(cache, tmp_path, monkeypatch):
    with open(os.path.join(GENERATED, "planar2r.py"), encoding="utf-8") as fh:
        text = fh.read()
    edited = tmp_path / "planar2r.py"
    edited.write_text(text + "# edited\n")
    with pytest.raises(StaleGeneratedError):
        ikgen.load(str(edited), compiled=True)
    out = run_cli("compile", str(edited))
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "edited by hand" in out.stderr
    clean = tmp_path / "clean" / "planar2r.py"
    clean.parent.mkdir()
    clean.write_text(text)
    out = run_cli("compile", str(clean), env={"CC": "/bin/false"})
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "C compiler" in out.stderr, out.stderr
    assert not os.path.exists(twin_dir(str(clean)))  # nothing half-written
    monkeypatch.setenv("CC", "/bin/false")  # the API compiles in a child process: its error comes back as one line
    with pytest.raises(ikgen.IkgenError, match="C compiler") as caught:
        ikgen.load(str(clean), compiled=True)
    assert "\n" not in str(caught.value)
    assert not [p for p in (cache / "compiled").iterdir() if p.name.startswith(".building")]
    with pytest.raises(ikgen.IkgenError, match="compiled"):
        ikgen.load(str(clean), compiled="yes")
