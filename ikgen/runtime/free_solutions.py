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


def lockable(robot) -> dict:
    """{joint name: (index, family)} of the robot's FREE_JOINTS (the joints whose locking leaves a
    chain with a closed form), made once per robot."""
    table = robot.__dict__.get("_lockable")
    if table is None:
        rows = getattr(robot.module, "FREE_JOINTS", ())
        table = {row[0]: (robot.joint_names.index(row[0]), row[1]) for row in rows}
        robot._lockable = table
    return table


def free_family(robot, joint: int):
    """The family name of the chain with ``joint`` (an index) locked, or None (no closed form:
    the free joint is then solved by sampled starts)."""
    found = lockable(robot).get(robot.joint_names[joint])
    return None if found is None else found[1]


def take_buffer(robot, joint: int, value: float) -> np.ndarray:
    """A free-joint buffer (float64[FREE_BUFFER]) from the robot's pool, with buf[0] = joint,
    buf[1] = value and buf[2] = 0.0 (the compiled call writes 1.0 there when the family holds);
    give it back with :func:`give_buffer`."""
    try:
        buf = robot.__dict__.setdefault("_free_buffers", []).pop()
    except IndexError:
        buf = np.empty(FREE_BUFFER)
    buf[0], buf[1], buf[2] = joint, value, 0.0
    return buf


def give_buffer(robot, buf) -> None:
    pool = robot.__dict__["_free_buffers"]
    if len(pool) < _POOL_MAX:
        pool.append(buf)


def call_free(robot, call, r, lower, upper, continuous, q0, joint: int, value: float):
    """(q (k, n), meta (k, 8), summary (6,), holds) of one ``all_free_into`` call; ``call`` is
    all_solutions' call of an all_* entry point (its buffers and retries), given the free
    buffer as the extra argument. holds: the family's conditions hold at this value (else the
    answers are still confirmed, but the set is not known to be complete)."""
    buf = take_buffer(robot, joint, value)
    try:
        q, meta, summary = call(robot, r, lower, upper, continuous, q0, entry=robot.module.all_free_into,
                                extra=(buf,))
        holds = bool(buf[2] == 1.0)
    finally:
        give_buffer(robot, buf)
    return q, meta, summary, holds
