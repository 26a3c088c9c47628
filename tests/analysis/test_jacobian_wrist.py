"""ik_all's singularity test takes det J from axes that meet in one point (analysis.closed_form.
jacobian_wrist, all_solutions_core.wrist_det): judged against numpy's determinant of the geometric
Jacobian built from an independent DH product, on random chains with the axes meeting at the tool
end and at the base, and against the test's own elimination on configurations at and near the
singularities."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ikgen import api
from ikgen.analysis.closed_form import jacobian_wrist
from ikgen.codegen.kernels import plan_kernels
from ikgen.runtime import all_solutions_core
from ikgen.symbolic.model import build_model
from tests.analysis.family_chains import dh_frames, random_rows, rows_yaml

# family of the random chain -> (first joint, count, at the tool end) of the meeting axes
CASES = {
    "spherical_two_parallel": (3, 3, 1.0),
    "spherical_two_intersecting_prismatic": (3, 3, 1.0),
    "spherical_mirrored": (0, 3, 0.0),
    "three_parallel": (4, 2, 1.0),
    "axes_1_2_meeting": (0, 2, 0.0),
}


def _rows(family, rng):
    rows = random_rows("general" if family == "axes_1_2_meeting" else family, rng)
    if family == "axes_1_2_meeting":  # frame 1's origin on axis 1: axes 1 and 2 meet, no other two
        rows[0]["a"] = 0.0
    return rows


def _geometric_jacobian(rows, q):
    """(6, 6) [v; w] about the tool point and the pose (4, 4), from the DH frames alone."""
    frames = dh_frames(rows, q)[0]
    p = frames[6, :3, 3]
    J = np.zeros((6, 6))
    for i, row in enumerate(rows):
        z, o = frames[i, :3, 2], frames[i, :3, 3]
        if row["type"] == "prismatic":
            J[:3, i] = z
        else:
            J[:3, i] = np.cross(z, p - o)
            J[3:, i] = z
    return J, frames[6]


def _wrist_of(rows, rng, tmp_path, name):
    path = tmp_path / f"{name}.yaml"
    path.write_text(rows_yaml(name, rows, rng))
    spec = api.read_spec(str(path))
    return np.array(jacobian_wrist(spec, plan_kernels(build_model(spec))[0]))


# one case in the fast subset; the others (each a random chain's kernels and a bisection per
# configuration, 4-12 s) with the slow tests
@pytest.mark.parametrize("family", [f if f == "three_parallel" else pytest.param(f, marks=pytest.mark.slow)
                                    for f in sorted(CASES)])
def test_the_meeting_axes_give_det_j(family, tmp_path):
    rng = np.random.default_rng(sum(map(ord, family)) + 1)
    rows = _rows(family, rng)
    wrist = _wrist_of(rows, rng, tmp_path, f"wrist_{family}")
    assert tuple(wrist[:3]) == CASES[family]
    work = np.empty(36)
    lower, upper = -np.full(6, 10.0), np.full(6, 10.0)
    none = np.zeros(6)
    verdicts = set()
    for k in range(120):
        q = rng.uniform(-math.pi, math.pi, 6)
        if k % 2 == 0:
            q = _near_singular(rows, q, rng)
        J, F = _geometric_jacobian(rows, q)
        scale = float(np.prod(np.linalg.norm(J, axis=0)))
        assert abs(all_solutions_core.wrist_det(J, F, wrist) - np.linalg.det(J)) <= 1e-12 * scale
        # the verdict is the elimination's, with or without the determinant's shortcut
        singular = all_solutions_core._singular(J, F, 6, 6, work, lower, upper, wrist)
        assert singular == all_solutions_core._singular(J, F, 6, 6, work, lower, upper, none)
        verdicts.add(singular)
    assert verdicts == {False, True}  # configurations of both kinds were judged


def _near_singular(rows, q, rng):
    """q moved along a random direction onto det J = 0 (a sign change of det on a grid, then
    bisection), then off it by 1e-12 to 1e-3; q itself when det keeps its sign along the line."""
    u = rng.normal(size=6)
    u /= np.linalg.norm(u)
    t = np.linspace(-math.pi, math.pi, 33)
    d = np.array([np.linalg.det(_geometric_jacobian(rows, q + x * u)[0]) for x in t])
    change = np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]
    if not len(change):
        return q
    a, b = t[change[0]], t[change[0] + 1]
    da = d[change[0]]
    for _ in range(50):
        mid = 0.5 * (a + b)
        dm = np.linalg.det(_geometric_jacobian(rows, q + mid * u)[0])
        if np.sign(dm) == np.sign(da):
            a, da = mid, dm
        else:
            b = mid
    return q + (0.5 * (a + b) + rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-12, -3)) * u


def test_an_arm_without_meeting_axes_has_none(tmp_path):
    rng = np.random.default_rng(11)
    rows = random_rows("general", rng)  # every length and twist random
    assert not _wrist_of(rows, rng, tmp_path, "wrist_general").any()
