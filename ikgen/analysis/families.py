"""Which closed-form family a 6-joint chain belongs to, from its axes and points at q = 0 (the
product-of-exponentials form ``closed_form.chain_at_zero`` reads off the kernels).

A dispatch table: each family is a predicate on (axes, points, types, reach); the exact families
are tried first in the table's order, each on the chain and then on the chain read from the tool
back to the base (``family_geometry.mirror_chain``: a spherical joint at the base is a spherical
wrist of the mirrored chain), then the search families (``search_classify``) where that module is
present. The first that holds names the family; ``None``: no closed form.

Tolerances: axes are parallel when |h_i x h_j| < PARALLEL_TOL, lines meet when their distance is
below MEET_TOL times the reach (the largest of 1 m and the distances of the tool and the axis
points from the base), and a family's "general" axes must be at least GENERIC_TOL away from the
special case they would otherwise fall into (a near miss is no family: its closed form would be
ill-conditioned and the numeric loop serves it better).
"""
from __future__ import annotations

import numpy as np

from ikgen.runtime.family_geometry import (
    GENERIC_TOL,
    MEET_TOL,
    PARALLEL_TOL,
    meeting_point,
    mirror_chain,
)

# PARALLEL_TOL: |h_i x h_j| below it, parallel axes; MEET_TOL (relative to the reach): axes this
# close meet; GENERIC_TOL: |h_i x h_j| above it, clearly not parallel (family_geometry, shared
# with the run-time test of a locked chain)
POE_TOL = 1e-9        # the product-of-exponentials form must match FK this closely (relative)


def parallel(h1, h2) -> bool:
    return float(np.linalg.norm(np.cross(h1, h2))) < PARALLEL_TOL


def apart(h1, h2) -> bool:
    """Clearly not parallel."""
    return float(np.linalg.norm(np.cross(h1, h2))) > GENERIC_TOL


def meet(o1, h1, o2, h2, reach) -> bool:
    """Two clearly non-parallel lines that meet (to MEET_TOL of the reach)."""
    n = np.cross(h1, h2)
    norm = float(np.linalg.norm(n))
    if norm <= GENERIC_TOL:
        return False
    return abs(float(np.dot(o2 - o1, n))) / norm <= MEET_TOL * reach


def _three_parallel(axes, points, types, reach):
    """Axes 2, 3, 4 parallel, 1 and 5 not parallel to them, 5 and 6 meeting: the UR arms."""
    h1, h2, h3, h4, h5, h6 = axes
    return (all(t == "revolute" for t in types) and parallel(h2, h3) and parallel(h2, h4)
            and apart(h2, h1) and apart(h2, h5) and meet(points[4], h5, points[5], h6, reach))


def _spherical_wrist(axes, points, reach):
    """Axes 4, 5, 6 meet in one point (4 and 5 at c, and 6 through c; 5 and 6 not parallel)."""
    h4, h5, h6 = axes[3:]
    o4, o5, o6 = points[3:]
    if not (meet(o4, h4, o5, h5, reach) and apart(h5, h6)):
        return False
    n = np.cross(h4, h5)
    c = o4 + np.dot(np.cross(o5 - o4, h5), n) / np.dot(n, n) * h4  # on line 4, nearest line 5
    return float(np.linalg.norm(np.cross(c - o6, h6))) <= MEET_TOL * reach


def _revolute(types, joints):
    return all(types[i] == "revolute" for i in joints)


def _spherical_two_parallel(axes, points, types, reach):
    """A spherical wrist; axes 2, 3 parallel, axis 1 not: the Puma 560, KUKA KR arms."""
    h1, h2, h3 = axes[:3]
    return (_revolute(types, range(6)) and _spherical_wrist(axes, points, reach) and parallel(h2, h3)
            and apart(h1, h2))


def _spherical_two_intersecting(axes, points, types, reach):
    """A spherical wrist; axes 1, 2 meet, axis 3 revolute and not through that point (else the
    position would not fix q3), nor parallel to axis 2."""
    h1, h2, h3 = axes[:3]
    if not (_revolute(types, range(6)) and _spherical_wrist(axes, points, reach)
            and meet(points[0], h1, points[1], h2, reach) and apart(h2, h3)):
        return False
    p12 = meeting_point(points[0], h1, points[1], h2)
    return float(np.linalg.norm(np.cross(p12 - points[2], h3))) > GENERIC_TOL * reach


def _spherical_two_intersecting_prismatic(axes, points, types, reach):
    """A spherical wrist, axes 1, 2 meeting, joint 3 prismatic: the Stanford arm."""
    h1, h2 = axes[:2]
    return (types[2] == "prismatic" and _revolute(types, (0, 1, 3, 4, 5))
            and _spherical_wrist(axes, points, reach) and meet(points[0], h1, points[1], h2, reach))


def _spherical_general(axes, points, types, reach):
    """A spherical wrist and no other special geometry needed (sp5: axes 1, 2 and 2, 3 not parallel)."""
    h1, h2, h3 = axes[:3]
    return (_revolute(types, range(6)) and _spherical_wrist(axes, points, reach) and apart(h1, h2)
            and apart(h2, h3))


# the exact families, tried in this order (a chain may satisfy several: the first is the cheapest
# and best conditioned)
EXACT_FAMILIES = (
    ("three_parallel", _three_parallel),
    ("spherical_two_parallel", _spherical_two_parallel),
    ("spherical_two_intersecting", _spherical_two_intersecting),
    ("spherical_two_intersecting_prismatic", _spherical_two_intersecting_prismatic),
    ("spherical", _spherical_general),
)


def _search_classifier():
    """classify_search(axes, points) of the search families (imported here: it reads this
    module's tolerances)."""
    from ikgen.analysis.search_classify import classify_search

    return classify_search


def classify(axes, points, types, reach=1.0):
    """The family name of the chain (axes (6, 3), points (6, 3), types: "revolute"/"prismatic"
    per joint; see the module docstring), with ``_mirrored`` when it holds for the mirrored
    chain; None when no family does."""
    axes, points = np.asarray(axes, dtype=float), np.asarray(points, dtype=float)
    M = np.eye(4)  # the tool pose does not enter any family's test
    axes_m, points_m, _ = mirror_chain(axes, points, M)
    types_m = list(types)[::-1]
    for name, holds in EXACT_FAMILIES:
        if holds(axes, points, types, reach):
            return name
        if holds(axes_m, points_m, types_m, reach):
            return name + "_mirrored"
    if all(t == "revolute" for t in types):
        return _search_classifier()(axes, points)
    return None


# what each family is and how its closed form solves it (the generated module's comment and
# CLOSED_FORM_METHOD)
_DOCS = {
    "three_parallel": "axes 2-4 parallel and axes 5, 6 meeting (the UR family)",
    "spherical_two_parallel": "a spherical wrist (axes 4-6 meet) and axes 2, 3 parallel (Puma, KUKA KR)",
    "spherical_two_intersecting": "a spherical wrist (axes 4-6 meet) and axes 1, 2 meeting",
    "spherical_two_intersecting_prismatic": ("a spherical wrist (axes 4-6 meet), axes 1, 2 meeting and "
                                             "joint 3 prismatic (the Stanford arm)"),
    "spherical": "a spherical wrist (axes 4-6 meet), general axes 1-3",
}
_WRIST = "q5 sp4 (half-angle form), q6 sp1, q4 sp1"
_DOCS.update({
    "two_parallel": "axes 2, 3 parallel (a 1-D search over one joint)",
    "two_intersecting": "axes 5, 6 meeting (a 1-D search over one joint)",
    "general_6r": "a general 6R chain (a 2-D search over two joints)",
})
_METHODS = {
    "two_parallel": "search: a sampled 1-D error function over one joint, zeros bracketed and refined, sp-based inner solve",
    "two_intersecting": "search: a sampled 1-D error function over one joint, zeros bracketed and refined, sp-based inner solve",
    "general_6r": "search: a 2-D grid over (q1, q2) with sp5 inside, Newton refinement",
    "three_parallel": ("exact, up to 8 answers: q1 sp4, q5 sp4 (half-angle form), q6 sp1, q2+q3+q4 sp1, "
                       "q3 sp3, q2 sp1"),
    "spherical_two_parallel": f"exact, up to 8 answers: q1 sp4, q3 sp3, q2 sp1, {_WRIST}",
    "spherical_two_intersecting": f"exact, up to 8 answers: q3 sp3, q1 q2 sp2, {_WRIST}",
    "spherical_two_intersecting_prismatic": f"exact, up to 8 answers: q3 quadratic, q1 q2 sp2, {_WRIST}",
    "spherical": f"exact, up to 8 answers: q1 q2 q3 sp5 (quartic), {_WRIST}",
}


def _base(kind):
    return kind[:-len("_mirrored")] if kind.endswith("_mirrored") else kind


def family_doc(kind) -> str:
    """One line on the family (a generated module's comment)."""
    if kind is None:
        return "none for this arm; every start is numeric"
    text = _DOCS.get(_base(kind), "solved by search (search_classify)")
    if kind.endswith("_mirrored"):
        text += ", on the chain read from the tool to the base (joints 6..1)"
    return text + "; a DLS solve starts from the answer nearest q0"


def family_method(kind) -> str:
    """How the family's closed form solves the chain ('' for none)."""
    if kind is None:
        return ""
    return _METHODS.get(_base(kind), "search (search_families)")
