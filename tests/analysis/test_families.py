"""The closed-form families (analysis/families.py, runtime/spherical.py, runtime/closed_form.py):
each robot gets its family and a near miss none; on the robots and on held-out random chains of
each family (DH files written here, random geometry and limits), every answer ``<family>_all``
gives reaches the target by an independent numpy DH product to 1e-10, the answers are distinct,
and their count equals that of a dense numeric search that knows nothing of closed forms; the
seed is the nearest answer within the limits."""
from __future__ import annotations

import math

import numpy as np
import pytest
from tests.analysis.family_chains import (
    classify_file,
    dense_search,
    dh_fk,
    joint_distance,
    random_rows,
    rows_yaml,
)
from tests.helpers import ROBOTS

from generated import iiwa14, panda, panda_urdf, planar2r, planar3r, puma560, scara, stanford, ur5, ur5_urdf
from ikgen.analysis.families import classify
from ikgen.analysis.search_classify import SEARCH_FAMILIES
from ikgen.runtime import family_solvers
from ikgen.runtime.family_geometry import pack_geometry
from ikgen.runtime.layout import CLOSED_FORM_MAX_ANSWERS, CLOSED_FORM_WORK

PI = math.pi
# the published DH tables (standard convention), independent of the robot files' parsing
PUBLISHED = {
    "ur5": [(0, PI / 2, 0.089159), (-0.425, 0, 0), (-0.39225, 0, 0), (0, PI / 2, 0.10915), (0, -PI / 2, 0.09465),
            (0, 0, 0.0823)],
    "puma560": [(0, PI / 2, 0), (0.4318, 0, 0), (0.0203, -PI / 2, 0.15005), (0, PI / 2, 0.4318), (0, -PI / 2, 0),
                (0, 0, 0)],
    "stanford": [(0, -PI / 2, 0.412), (0, PI / 2, 0.154), (0, 0, 0), (0, -PI / 2, 0), (0, PI / 2, 0),
                 (0, 0, 0.263)],
}
FAMILIES = ["three_parallel", "spherical_two_parallel", "spherical_two_intersecting",
            "spherical_two_intersecting_prismatic", "spherical", "spherical_mirrored",
            "spherical_two_intersecting_mirrored"]


def _rows(name):
    return [{"a": a, "alpha": alpha, "d": d, "theta": 0.0, "type": "prismatic" if (name, i) == ("stanford", 2)
             else "revolute"} for i, (a, alpha, d) in enumerate(PUBLISHED[name])]


def test_each_robot_gets_its_family():
    expected = {ur5: "three_parallel", ur5_urdf: "three_parallel", puma560: "spherical_two_parallel",
                stanford: "spherical_two_intersecting_prismatic"}
    for module, kind in expected.items():
        assert module.CLOSED_FORM == kind and module.CLOSED_FORM_JOINTS == (0, 1, 2, 3, 4, 5)
        assert module.closed_form_seed is getattr(family_solvers, kind + "_seed")
        assert module.closed_form_all is getattr(family_solvers, kind + "_all")
        assert kind in module.CLOSED_FORM_METHOD or module.CLOSED_FORM_METHOD.startswith("exact")
    for module in (iiwa14, panda, panda_urdf, planar2r, planar3r, scara):  # 7 joints, fewer than 6
        assert module.CLOSED_FORM is None and module.CLOSED_FORM_GEOMETRY.shape == (0,)


@pytest.mark.slow  # builds the arm's model with sympy (a few seconds)
def test_a_wrist_that_misses_its_centre_by_a_tenth_of_a_millimetre_has_no_family(tmp_path):
    """The Puma 560 with a = 1e-4 m on joint 5: axes 4-6 no longer meet, so no exact family holds
    and it falls through to the 1-D search over its parallel axes 2 and 3."""
    text = (ROBOTS / "puma560.yaml").read_text(encoding="utf-8")
    text = text.replace("{name: wrist_2,  a: 0,", "{name: wrist_2,  a: 0.0001,")
    path = tmp_path / "puma_offset.yaml"
    path.write_text(text.replace("name: puma560\n", "name: puma_offset\n", 1))
    assert classify_file(path)[0] == "two_parallel"


def test_classification_tolerances_on_axes_and_points():
    """A UR-like chain is three_parallel; turning axis 3 by 1e-6 rad or moving axis 6 off axis 5
    by 1e-6 m makes it no exact family (a search family then); read backwards it is the mirrored
    family."""
    z, y = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
    axes = np.array([z, y, y, y, -z, y])
    points = np.array([[0, 0, 0.1], [0, 0, 0.1], [0.4, 0, 0.1], [0.8, 0, 0.1], [0.8, 0.1, 0.1], [0.8, 0.1, 0.0]])
    types = ["revolute"] * 6
    assert classify(axes, points, types) == "three_parallel"
    tilted = axes.copy()
    tilted[2] = [0.0, math.cos(1e-6), math.sin(1e-6)]
    assert classify(tilted, points, types) in (None, *SEARCH_FAMILIES)
    moved = points.copy()
    moved[5, 2] -= 1e-6
    moved[5, 0] += 1e-6
    assert classify(axes, moved, types) in (None, *SEARCH_FAMILIES)
    back_axes, back_points = -axes[::-1], points[::-1]
    assert classify(back_axes, back_points, types) == "three_parallel_mirrored"


def _check_answers(rows, kind, g, targets, q_true, all_fn):
    """Every exact answer reaches its target (numpy DH FK, 1e-10), answers are distinct, the true
    q is among them, and the count equals the dense search's (rerun with more starts where they
    differ); returns the histogram of counts."""
    prismatic = np.array([row["type"] == "prismatic" for row in rows])
    q_out, exact_out = np.zeros((CLOSED_FORM_MAX_ANSWERS, 6)), np.zeros(CLOSED_FORM_MAX_ANSWERS)
    sets = []
    for T, qt in zip(targets, q_true, strict=True):
        count = all_fn(g, T, q_out, exact_out)
        exact = q_out[:count][exact_out[:count] == 1.0].copy()
        assert np.all(np.abs(exact[:, ~prismatic]) <= PI)
        for qa in exact:
            assert np.abs(dh_fk(rows, qa) - T).max() < 1e-10
        for i in range(len(exact)):
            assert all(joint_distance(exact[i], exact[j], prismatic) > 1e-6 for j in range(i))
        # the true q among them (1e-4: near a singular pose, configurations 1e-5 apart all reach it to 1e-12)
        assert min(joint_distance(qa, qt, prismatic) for qa in exact) < 1e-4
        sets.append(exact)
    reference = dense_search(rows, targets, starts=24, iterations=30, step_max=1.0)
    differ = [i for i, (s, r) in enumerate(zip(sets, reference)) if len(s) != len(r)]
    if differ:  # the search's misses: many more starts on those targets only
        again = dense_search(rows, targets[differ], starts=512, seed=1, iterations=30, step_max=1.0)
        for i, r in zip(differ, again):
            reference[i] = r
    for s, r in zip(sets, reference):
        assert len(s) == len(r)
        assert all(min(joint_distance(a, b, prismatic) for b in s) < 1e-6 for a in r)
    return np.bincount([len(s) for s in sets])


@pytest.mark.slow  # compiles each family's solver
@pytest.mark.parametrize("family", FAMILIES)
def test_a_random_chain_of_each_family_has_every_answer(family, tmp_path):
    rng = np.random.default_rng(sum(map(ord, family)))
    rows = random_rows(family, rng)
    path = tmp_path / f"held_out_{family}.yaml"
    path.write_text(rows_yaml(f"held_out_{family}", rows, rng))
    kind, g, spec = classify_file(path)
    assert kind == family
    q_true = rng.uniform(-PI, PI, (200, 6))
    q_true[:, 2] = rng.uniform(-1.0, 1.0, 200) if rows[2]["type"] == "prismatic" else q_true[:, 2]
    targets = dh_fk(rows, q_true)
    counts = _check_answers(rows, kind, g, targets, q_true, getattr(family_solvers, kind + "_all"))
    assert len(counts) > 3 and counts[2:].sum() == 200  # several counts met, always 2 or more
    # the seed: the answer nearest q0 among those within the (random) limits, as a brute force picks it
    lower = np.array([j.lower for j in spec.joints])
    upper = np.array([j.upper for j in spec.joints])
    seed = getattr(family_solvers, kind + "_seed")
    q_out, exact_out = np.zeros((CLOSED_FORM_MAX_ANSWERS, 6)), np.zeros(CLOSED_FORM_MAX_ANSWERS)
    prismatic = np.array([row["type"] == "prismatic" for row in rows])
    continuous = np.zeros(6, dtype=bool)
    for T in targets[:50]:
        q0 = rng.uniform(lower, upper)
        q, work = np.zeros(6), np.zeros(CLOSED_FORM_WORK)
        found = seed(g, T, q0, 6, lower, upper, continuous, q, work)
        count = family_solvers.__dict__[kind + "_all"](g, T, q_out, exact_out)
        inside = []
        for qa, ex in zip(q_out[:count], exact_out[:count]):
            shifted = np.where(prismatic, qa, qa + 2 * PI * np.round((q0 - qa) / (2 * PI)))
            shifted = np.where(~prismatic & (shifted > upper), shifted - 2 * PI, shifted)
            shifted = np.where(~prismatic & (shifted < lower), shifted + 2 * PI, shifted)
            if np.all((shifted >= lower) & (shifted <= upper)):
                dist = np.sum(np.where(prismatic, 0.5 * (shifted - q0) ** 2, 1 - np.cos(shifted - q0)))
                inside.append((-float(ex > 0), dist, shifted, ex))  # exact answers first, then the nearest
        assert found == bool(inside)
        if inside:
            *_, best, ex = min(inside, key=lambda item: item[:2])
            assert np.abs(q - best).max() < 1e-9
            assert ex <= 0.0 or np.abs(dh_fk(rows, q) - T).max() < 1e-10


@pytest.mark.slow  # compiles the robots' family solvers
@pytest.mark.parametrize("module", [puma560, stanford], ids=lambda m: m.NAME)  # the UR5: test_closed_form.py
def test_each_robot_has_every_answer(module):
    rng = np.random.default_rng(7)
    rows = _rows(module.NAME)
    q_true = rng.uniform(module.Q_LOWER, module.Q_UPPER, (200, 6))
    targets = dh_fk(rows, q_true)
    # the published table and the robot file agree (the file's FK through the family's geometry)
    counts = _check_answers(rows, module.CLOSED_FORM, module.CLOSED_FORM_GEOMETRY, targets, q_true,
                            module.closed_form_all)
    assert counts.sum() == 200


@pytest.mark.slow  # compiles the mirrored family's solver
def test_the_panda_with_joint_7_locked_is_a_mirrored_spherical_wrist():
    """Joints 1-3 of the Panda meet at the shoulder and axes 5, 6 meet: read from the tool, a
    spherical wrist with two intersecting axes. Its answers reach the pose (numpy POE of the
    7-joint chain with q7 at its locked value)."""
    from ikgen.analysis.closed_form import chain_at_zero, poe_fk
    from ikgen.codegen.kernels import plan_kernels
    from ikgen.symbolic.model import build_model
    from ikgen import api

    spec = api.read_spec(str(ROBOTS / "panda.yaml"))
    axes, points, M, reach = chain_at_zero(spec, plan_kernels(build_model(spec))[0])
    q7 = 0.3
    E7 = poe_fk(axes[6:], points[6:], ["revolute"], np.eye(4), [q7])
    M6 = E7 @ M
    kind = classify(axes[:6], points[:6], ["revolute"] * 6, reach)
    assert kind == "spherical_two_intersecting_mirrored"
    g = pack_geometry(kind, axes[:6], points[:6], M6)
    rng = np.random.default_rng(3)
    q_out, exact_out = np.zeros((CLOSED_FORM_MAX_ANSWERS, 6)), np.zeros(CLOSED_FORM_MAX_ANSWERS)
    for _ in range(200):
        q = rng.uniform(panda.Q_LOWER, panda.Q_UPPER)
        q[6] = q7
        T = poe_fk(axes, points, ["revolute"] * 7, M, q)
        count = family_solvers.spherical_two_intersecting_mirrored_all(g, T, q_out, exact_out)
        exact = q_out[:count][exact_out[:count] == 1.0]
        assert len(exact) >= 2
        for qa in exact:
            assert np.abs(poe_fk(axes, points, ["revolute"] * 7, M, [*qa, q7]) - T).max() < 1e-10
        assert min(joint_distance(qa, q[:6], np.zeros(6, bool)) for qa in exact) < 1e-6
