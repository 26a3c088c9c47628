"""Which joints of a 7-joint arm can be locked to leave a 6-joint chain of an exact closed-form
family (the "free-joint" closed form), classified at build time.

Joint k locked at v: T(q) = e1 ... ek(v) ... e7 M. The 6 other joints form a chain whose axes and
points are those of the arm at q = 0 for the joints before k and, for the joints after k, moved by
ek(v) (h' = Rk(v) h, o' = ek(v)(o)); its tool pose at zero is M' = ek(v) M (``locked_chain``). The
relations among the joints on one side of k do not depend on v, those across k do: the family is
accepted only when it holds at every one of ``_CHECK_V`` (values that are not special), so that a
value where it degenerates (the iiwa's q3 = 0, where axes 2 and 4 line up) is the exception the
run time notices (``runtime.free_joint``), not the rule.

Only the spherical families (a spherical wrist or, mirrored, a spherical shoulder; axes 1-3 in
any of their forms) are offered: their jitted solver takes its variant as a run-time value, so
one compiled function serves every lockable joint of every arm. ``runtime.free_joint`` packs the
geometry at v and documents the module constants this writes.
"""
from __future__ import annotations

import numpy as np

from ikgen.analysis.families import EXACT_FAMILIES, family_method
from ikgen.runtime.family_geometry import mirror_chain
from ikgen.runtime.layout import FREE_KINDS, free_geometry_size
from ikgen.runtime.rotations import axis_angle_matrix

# values of the locked joint the family must hold at (rad or m): none of them special
_CHECK_V = (0.4137, -1.2291, 2.0563, -2.7182, 0.9071, 1.6180, -0.5772)


def joint_motion(h, o, kind, v) -> np.ndarray:
    """e(v) (4, 4): the rotation by v about the line through o along h, or the translation v h."""
    E = np.eye(4)
    if kind == "prismatic":
        E[:3, 3] = v * np.asarray(h)
    else:
        E[:3, :3] = axis_angle_matrix(h, v)
        E[:3, 3] = o - E[:3, :3] @ o
    return E


def locked_chain(axes, points, types, M, k, v):
    """(axes (6, 3), points (6, 3), types (6), M' (4, 4)) of the chain with joint k locked at v."""
    axes, points, M = (np.asarray(a, dtype=float) for a in (axes, points, M))
    E = joint_motion(axes[k], points[k], types[k], v)
    keep = [i for i in range(len(types)) if i != k]
    h = np.array([axes[i] if i < k else E[:3, :3] @ axes[i] for i in keep])
    o = np.array([points[i] if i < k else E[:3, :3] @ points[i] + E[:3, 3] for i in keep])
    return h, o, [types[i] for i in keep], E @ M


def _holds(holds, axes, points, types, M, reach, mirrored):
    """Does the family test ``holds`` pass on the chain (read from the tool when mirrored)?"""
    if mirrored:
        axes, points, _ = mirror_chain(axes, points, M)
        types = types[::-1]
    return holds(axes, points, types, reach)


def lockable_family(axes, points, types, M, reach, k):
    """The first spherical family (with ``_mirrored`` when it holds on the chain read from the
    tool) that the chain with joint k locked belongs to at every value of _CHECK_V; None when none
    does."""
    chains = [locked_chain(axes, points, types, M, k, v) for v in _CHECK_V]
    for name, holds in EXACT_FAMILIES:
        for mirrored in (False, True):
            kind = name + ("_mirrored" if mirrored else "")
            if kind in FREE_KINDS and all(_holds(holds, h, o, t, Mv, reach, mirrored) for h, o, t, Mv in chains):
                return kind
    return None


def free_joint_table(spec, chain):
    """[(joint index, joint name, family)] of the lockable joints of a 7-joint pose arm (chain:
    ``closed_form.chain_at_zero``'s (axes, points, M, reach), or None); [] for other arms."""
    if spec.task != "pose" or spec.dof != 7 or chain is None:
        return []
    axes, points, M, reach = chain
    types = [j.type for j in spec.joints]
    table = []
    for k in range(spec.dof):
        kind = lockable_family(axes, points, types, M, reach, k)
        if kind is not None:
            table.append((k, spec.joints[k].name, kind))
    return table


def free_joint_geometry(spec, chain, table, start_joint=-1) -> list[float]:
    """The module constant FREE_JOINT_GEOMETRY (``runtime.free_joint``'s layout), [] without a
    lockable joint. start_joint: the joint a plain solve's closed-form start keeps at q0's value
    (-1: a plain solve has no closed-form start)."""
    if not table:
        return []
    axes, points, M, reach = chain
    n = spec.dof
    kinds = [-1.0] * n
    for k, _, kind in table:
        kinds[k] = float(FREE_KINDS.index(kind))
    prismatic = [1.0 if j.type == "prismatic" else 0.0 for j in spec.joints]
    g = [*kinds, *prismatic, *np.asarray(axes).ravel(), *np.asarray(points).ravel(), *np.asarray(M).ravel(),
         float(start_joint), float(reach)]
    assert len(g) == free_geometry_size(n)
    return g


def free_joint_doc(table) -> list[tuple[str, str, str]]:
    """(joint name, family, method) rows for the module's FREE_JOINTS and its docstring."""
    return [(name, kind, family_method(kind)) for _, name, kind in table]


def plain_start_joint(table, n=7) -> int:
    """The joint a plain solve (no joint locked) keeps at q0's value for its closed-form start
    (runtime/free_joint.py): of the joints whose family is the cheapest (families.EXACT_FAMILIES'
    order), the one nearest the middle of the chain (the elbow: its value moves the tool least
    among them and leaves the most targets reachable with the other six within their limits);
    -1 without a lockable joint. Measured against numeric starts only (docs/redundancy.md): the
    Panda's panda_joint6 and the iiwa's A3 cut the median plain solve by 10 and 15 %."""
    if not table:
        return -1
    order = [name for name, _ in EXACT_FAMILIES]

    def rank(row):
        k, _, kind = row
        base = kind.removesuffix("_mirrored")
        return order.index(base), abs(2 * k - (n - 1)), k

    return min(table, key=rank)[0]
