"""Every closed-form family's two jitted entry points, by name, for the generated modules
(``CLOSED_FORM = '<family>'`` selects ``<family>_seed`` and ``<family>_all`` here):

    <family>_seed(g, target, q0, locked, lower, upper, continuous, q, work) -> bool
        the answer nearest q0 within the limits into q (the DLS loop's closed-form start);
        work: float64[layout.CLOSED_FORM_WORK]; locked: the one locked joint (its value in q on
        entry) or -1, read only by the free-joint start of a 7-joint arm (free_joint.py): a
        6-joint arm's locked solve has no closed-form start
    <family>_all(g, target, q_out, exact_out) -> int
        every raw answer: q_out float64[layout.CLOSED_FORM_MAX_ANSWERS, 6] (angles in [-pi, pi],
        prismatic values as they are, limits not applied, turns not expanded), exact_out
        float64[MAX] (1.0 exact, 0.0 least squares or approximate: ik_all polishes it, -1.0 least
        squares of a branch out of reach: ik_all skips it; closed_form_pick); returns the count

g is the family's geometry (family_geometry.pack_geometry), target (4, 4) T_base_tool.
"""
from __future__ import annotations

from ikgen.runtime.closed_form import (  # noqa: F401  (re-exported by name)
    no_all,
    no_seed,
    three_parallel_all,
    three_parallel_mirrored_all,
    three_parallel_mirrored_seed,
    three_parallel_seed,
)
from ikgen.runtime.spherical import (  # noqa: F401  (re-exported by name)
    spherical_all,
    spherical_mirrored_all,
    spherical_mirrored_seed,
    spherical_seed,
    spherical_two_intersecting_all,
    spherical_two_intersecting_mirrored_all,
    spherical_two_intersecting_mirrored_seed,
    spherical_two_intersecting_prismatic_all,
    spherical_two_intersecting_prismatic_mirrored_all,
    spherical_two_intersecting_prismatic_mirrored_seed,
    spherical_two_intersecting_prismatic_seed,
    spherical_two_intersecting_seed,
    spherical_two_parallel_all,
    spherical_two_parallel_mirrored_all,
    spherical_two_parallel_mirrored_seed,
    spherical_two_parallel_seed,
)
from ikgen.runtime.search_families import (  # noqa: F401  (re-exported by name)
    two_intersecting_all,
    two_intersecting_seed,
    two_parallel_all,
    two_parallel_seed,
)
from ikgen.runtime.search_general import general_6r_all, general_6r_seed  # noqa: F401
