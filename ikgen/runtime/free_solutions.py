"""``ik_all`` with a free joint that has a closed form: the Python side of ``free_joint``.

A 7-joint arm whose module lists the joint in FREE_JOINTS (``analysis/free_joint.py``) solves
``ik_all(target, free={name: v})`` in one compiled call, the module's ``all_free_into``: the chain
with the joint locked at v solved by its family's closed form (``runtime/free_joint.py``), each
answer polished and confirmed by the loop within the locked limits, de-duplicated and sorted, as
``all_into`` does for a 6-joint arm (a plain request goes to ``all_free_at`` instead, the same
call with the settings by address: ``all_solutions.AllSolver._solve_free``). Each call takes its
own free-joint buffer from a per-robot pool, so calls from several threads never share one.

No numba here: the compiled call is the module's.
"""
from __future__ import annotations

import numpy as np

from ikgen.runtime.layout import FREE_BUFFER

_POOL_MAX = 8


def free_family(robot, joint: int):
    """The family name of the chain with ``joint`` (an index) locked, or None (no closed form:
    the free joint is then solved by sampled starts)."""
    name = robot.joint_names[joint]
    for row in getattr(robot.module, "FREE_JOINTS", ()):
        if row[0] == name:
            return row[1]
    return None


def call_free(robot, call, r, lower, upper, continuous, q0, joint: int, value: float):
    """(q (k, n), meta (k, 8), summary (6,), holds) of one ``all_free_into`` call; ``call`` is
    all_solutions' call of an all_* entry point (its buffers and retries), given the free
    buffer as the extra argument. holds: the family's conditions hold at this value (else the
    answers are still confirmed, but the set is not known to be complete)."""
    pool = robot.__dict__.setdefault("_free_buffers", [])
    try:
        buf = pool.pop()
    except IndexError:
        buf = np.empty(FREE_BUFFER)
    try:
        buf[0] = joint
        buf[1] = value
        buf[2] = 0.0
        q, meta, summary = call(robot, r, lower, upper, continuous, q0, entry=robot.module.all_free_into,
                                extra=(buf,))
        holds = bool(buf[2] == 1.0)
    finally:
        if len(pool) < _POOL_MAX:
            pool.append(buf)
    return q, meta, summary, holds
