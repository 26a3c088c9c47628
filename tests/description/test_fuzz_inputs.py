"""Property tests: random YAML trees and mutated robot files only ever raise
IkgenError subclasses; the solver's outputs are finite and its `converged` flag is honest
(checked against independent numpy FK). Example counts are modest to keep the file fast."""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import ikgen
from ikgen.errors import IkgenError
from tests.helpers import ROOT

ROBOT_TEXTS = {p.name: p.read_text(encoding="utf-8") for p in sorted((ROOT / "robots").glob("*.yaml"))}
_TMP = tempfile.TemporaryDirectory(prefix="ikgen-fuzz-")
FUZZ_FILE = Path(_TMP.name) / "fuzz.yaml"

REAL_KEYS = ["name", "description", "joints", "parameters", "fk", "points", "convention", "task", "base", "tool",
             "type", "limits", "a", "alpha", "d", "theta", "xyz", "rpy", "x", "y", "L1", "theta1", "urdf"]
EXPRESSIONS = ["theta1", "L1*cos(theta1)", "pi/2", "-2*pi", "sin(", "1/0", "__import__('os')", "theta1**99",
               "atan2(theta1, 1)", "x.y", "1e400", "log(0)", "sqrt(-1)", "((((theta1))))", "a[0]", "", "  "]
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 6, 10 ** 6), st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(EXPRESSIONS + REAL_KEYS + ["revolute", "prismatic", "continuous", "standard", "modified",
                                               "pose", "position", "revolut"]),
    st.text(max_size=12),
)
keys = st.one_of(st.sampled_from(REAL_KEYS), st.text(min_size=1, max_size=8))
trees = st.recursive(scalars, lambda children: st.one_of(
    st.lists(children, max_size=5), st.dictionaries(keys, children, max_size=5)), max_leaves=25)
documents = st.one_of(trees, st.dictionaries(st.sampled_from(REAL_KEYS), trees, min_size=1, max_size=8))


def read_only_ikgen_errors(data: bytes):
    FUZZ_FILE.write_bytes(data)
    try:
        spec = ikgen.read_spec(FUZZ_FILE)
    except IkgenError as exc:
        assert "\n" not in str(exc), str(exc)
        return None
    return spec


@settings(max_examples=150, **SETTINGS)
@given(documents)
@example({"fk": None, "\n": None})  # found by this test: a key with a newline gave a two-line message
@example({"name": "a\nb", "joints": ["x\ty"], "fk": {"x": "x"}})
def test_random_yaml_trees_raise_only_ikgen_errors(doc):
    text = yaml.safe_dump(doc, allow_unicode=True, default_flow_style=None)
    read_only_ikgen_errors(text.encode("utf-8"))


MUTATION_CHARS = list(":-[]{},&*!|>'\"#\t\n ") + ["0", "1e9", "nan", ".inf", "pi", "(", ")", "**", "__", "~",
                                                  "\u00e9", "\x00", "---", "? ", "!!python/object "]


@st.composite
def mutated_robot(draw):
    name = draw(st.sampled_from(sorted(ROBOT_TEXTS)))
    data = bytearray(ROBOT_TEXTS[name].encode("utf-8"))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["insert", "delete", "replace", "dup_line", "drop_line", "swap_lines",
                                     "byte"]))
        pos = draw(st.integers(0, max(len(data) - 1, 0)))
        if kind in ("insert", "replace"):
            piece = draw(st.sampled_from(MUTATION_CHARS)).encode("utf-8")
            data[pos:pos + (kind == "replace")] = piece
        elif kind == "delete":
            del data[pos:pos + draw(st.integers(1, 6))]
        elif kind == "byte":
            data[pos:pos] = bytes([draw(st.integers(0x80, 0xFF))])
        else:
            lines = bytes(data).split(b"\n")
            i = draw(st.integers(0, len(lines) - 1))
            j = draw(st.integers(0, len(lines) - 1))
            if kind == "dup_line":
                lines.insert(j, lines[i])
            elif kind == "drop_line":
                del lines[i]
            else:
                lines[i], lines[j] = lines[j], lines[i]
            data = bytearray(b"\n".join(lines))
    return name, bytes(data)


@settings(max_examples=200, **SETTINGS)
@given(mutated_robot())
def test_mutated_robot_files_raise_only_ikgen_errors(case):
    name, data = case
    spec = read_only_ikgen_errors(data)
    if spec is not None and name == "planar2r.yaml":
        # accepted: it must also generate (sympy + codegen) without a non-ikgen exception
        try:
            ikgen.api.render(FUZZ_FILE, out_dir=str(Path(_TMP.name) / "generated"))
        except IkgenError:
            pass


# -- the solver ---------------------------------------------------------------------------------------
def planar_fk(q):
    return np.array([math.cos(q[0]) + math.cos(q[0] + q[1]), math.sin(q[0]) + math.sin(q[0] + q[1])])


UR5_DH = [(0.0, math.pi / 2, 0.089159), (-0.425, 0.0, 0.0), (-0.39225, 0.0, 0.0),
          (0.0, math.pi / 2, 0.10915), (0.0, -math.pi / 2, 0.09465), (0.0, 0.0, 0.0823)]


def ur5_fk(q):
    T = np.eye(4)
    for qi, (a, alpha, d) in zip(q, UR5_DH):
        ct, st_, ca, sa = math.cos(qi), math.sin(qi), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st_ * ca, st_ * sa, a * ct], [st_, ct * ca, -ct * sa, a * st_],
                          [0, sa, ca, d], [0, 0, 0, 1]])
    return T


def quat_matrix(x, y, z, w):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rotation_angle(R):
    s = np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2
    return math.atan2(s, (np.trace(R) - 1) / 2)


finite = st.floats(-3.0, 3.0, allow_nan=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)
TOL = 1e-9
SLACK = 1e-12  # the solver's FK and numpy's differ in the last bits


@settings(max_examples=60, **SETTINGS)
@given(target=st.tuples(finite, finite), q0=st.tuples(angles, angles), method=st.sampled_from(["newton", "dls"]),
       max_iter=st.integers(0, 25), restarts=st.integers(0, 2))
def test_planar_solver_outputs_finite_and_honest(planar, target, q0, method, max_iter, restarts):
    r = planar.ik(list(target), q0=list(q0), method=method, tol=TOL, max_iter=max_iter, max_restarts=restarts)
    assert np.all(np.isfinite(r.q)) and math.isfinite(r.error)
    assert r.iterations <= max_iter and r.restarts <= restarts
    gap = np.abs(planar_fk(r.q) - np.array(target)).max()
    assert abs(r.error - gap) <= 1e-9 * max(1.0, gap)   # the error reported is the error at q
    if r.converged:
        assert gap < TOL + SLACK
    else:  # continuous joints: no limits, so not converged means the best q missed the target
        assert gap >= TOL - SLACK
    if np.hypot(*target) > 2.0 + 1e-9:
        assert not r.converged


@settings(max_examples=40, **SETTINGS)
@given(position=st.tuples(*[st.floats(-1.2, 1.2, allow_nan=False)] * 3),
       quat=st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 4).filter(lambda v: np.linalg.norm(v) > 0.1),
       orient=st.booleans(), q0=st.tuples(*[angles] * 6), method=st.sampled_from(["newton", "dls"]),
       max_iter=st.integers(0, 20), restarts=st.integers(0, 1),
       reachable=st.one_of(st.none(), st.tuples(*[angles] * 6)))
def test_ur5_solver_outputs_finite_and_honest(ur5, position, quat, orient, q0, method, max_iter, restarts,
                                              reachable):
    """reachable: None for a random pose (mostly unreachable), else q* with target = FK(q*)."""
    quat = np.array(quat) / np.linalg.norm(quat)
    target = np.eye(4)
    target[:3, :3] = quat_matrix(*quat)
    target[:3, 3] = position
    if reachable is not None:
        target = ur5_fk(reachable)
        position = tuple(target[:3, 3])
        q0 = tuple(np.clip(np.array(reachable) + 0.2 * np.array(q0) / math.pi, -math.pi, math.pi))  # nearby start
    r = ur5.ik(target if orient else list(position), q0=list(q0), method=method, tol=TOL, max_iter=max_iter,
               max_restarts=restarts)
    assert np.all(np.isfinite(r.q))
    for v in (r.error, r.position_error, r.orientation_error):
        assert math.isfinite(v)
    assert r.iterations <= max_iter and r.restarts <= restarts
    T = ur5_fk(r.q)
    pos_gap = np.linalg.norm(T[:3, 3] - np.array(position))
    rot_gap = rotation_angle(target[:3, :3].T @ T[:3, :3]) if orient else 0.0
    assert r.position_error == pytest.approx(pos_gap, rel=1e-6, abs=1e-12)
    if orient:
        assert r.orientation_error == pytest.approx(rot_gap, rel=1e-6, abs=1e-9)
    within = bool(np.all((r.q >= ur5.lower) & (r.q <= ur5.upper)))
    if r.converged:
        assert pos_gap < TOL + SLACK and rot_gap < TOL + 1e-10 and within
    elif within:
        assert max(pos_gap, rot_gap) >= TOL - 1e-10
