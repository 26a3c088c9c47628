"""Which answer ik returns: locked joints held exactly, max_step honoured (and the next start
tried), the accept hook rejecting answers and continuing, bad requests refused in one line, the
new options safe from many threads; on redundant arms the null-space refinement keeps the task
met (judged by an independent FK) and lowers the distance to the rest posture."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from ikgen import IKOptions, SolverInputError
from ikgen.runtime import codes


def _fk2(q):
    """The lecture's 2R arm (links 1, 1), independently of the generated kernels."""
    return np.array([math.cos(q[0]) + math.cos(q[0] + q[1]), math.sin(q[0]) + math.sin(q[0] + q[1])])


def _fk3(q):
    """The planar 3R arm (links 1, 1, 0.5)."""
    a, b, c = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return np.array([math.cos(a) + math.cos(b) + 0.5 * math.cos(c), math.sin(a) + math.sin(b) + 0.5 * math.sin(c)])


def _wrapped(d):
    return (np.asarray(d) + np.pi) % (2 * np.pi) - np.pi


def test_status_names_cover_the_new_codes():
    assert codes.STATUS_NAMES[codes.BEYOND_MAX_STEP] == "beyond_max_step"
    assert codes.STATUS_NAMES[codes.REJECTED] == "rejected"


def test_default_options_pack_as_before():
    """No answer-choice option: the loop's arrays keep their length (the answers their bits)."""
    params, iparams = IKOptions().to_arrays(2)
    assert params.shape == (6,) and iparams.shape == (7,)


def test_locked_joint_is_exact_and_the_rest_solved(planar2r):
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = planar2r.random_q(rng)
        lock = float(q[0])
        res = planar2r.ik(planar2r.fk(q), planar2r.random_q(rng), locked={"theta1": lock})
        assert res.converged
        assert res.q[0] == lock  # exactly, not to a tolerance
        assert np.abs(_fk2(res.q) - planar2r.fk(q)).max() < 1e-9


def test_a_lock_whose_value_changes_each_call_answers_as_its_own_options(planar2r):
    """ik(..., locked={name: v}) with a new v on every call packs the options once per set of joint
    names and writes v into a copy of the params: the answers are those of IKOptions(locked=...)
    bit for bit, and a bad value is still refused naming it."""
    rng = np.random.default_rng(8)
    before = len(planar2r._relock)
    for k in range(30):
        q = planar2r.random_q(rng)
        lock = float(q[1]) if k % 3 else int(round(q[1]))  # an int is a value too
        target, q0 = planar2r.fk(q), planar2r.random_q(rng)
        fast = planar2r.ik(target, q0, tol=1e-10, locked={"theta2": lock})
        own = planar2r.ik(target, q0, options=IKOptions(tol=1e-10, locked={"theta2": lock}))
        assert np.array_equal(fast.q, own.q) and fast.status == own.status and fast._info == own._info
        assert fast.q[1] == float(lock)
    assert len(planar2r._relock) == before + 1  # one packing for every value
    for bad, message in ((math.nan, "expected a finite number"), (True, "expected a finite number"),
                         ([0.3], "expected a finite number")):
        with pytest.raises(SolverInputError, match=f"^locked: theta2: {message}"):
            planar2r.ik([1.0, 1.0], [0.1, 0.2], tol=1e-10, locked={"theta2": bad})
    with pytest.raises(SolverInputError, match="^locked: 'elbow' is not a joint"):
        planar2r.ik([1.0, 1.0], [0.1, 0.2], tol=1e-10, locked={"elbow": 0.3})


def test_max_step_bounds_the_largest_joint_move(planar2r):
    rng = np.random.default_rng(4)
    bound = 0.4
    for _ in range(40):
        q = planar2r.random_q(rng)
        q0 = q + rng.uniform(-0.3, 0.3, 2)  # one answer lies within the bound...
        other = np.array([q[0] + q[1], -q[1]])  # ...and the other elbow (the same tip) usually does not
        q0 = np.where(rng.random() < 0.5, q0, other + rng.uniform(-0.3, 0.3, 2))
        res = planar2r.ik(planar2r.fk(q), q0, max_step=bound)
        move = np.abs(_wrapped(res.q - q0)).max()
        if res.converged:
            assert move <= bound + 1e-12
            assert np.abs(_fk2(res.q) - planar2r.fk(q)).max() < 1e-9
        else:
            assert res.status == "beyond_max_step" and move > bound
    # a start far from both answers: every answer is refused, and the status says so
    q = np.array([0.3, 1.2])
    res = planar2r.ik(planar2r.fk(q), np.array([2.5, -2.0]), max_step=0.2)
    assert res.status == "beyond_max_step" and not res.converged


def test_accept_rejects_and_the_solver_continues(planar2r):
    q = np.array([0.4, 1.1])
    target = planar2r.fk(q)
    seen = []

    def elbow_down(qa):
        seen.append(qa.copy())
        return bool(_wrapped(qa[1]) < 0)

    res = planar2r.ik(target, np.array([0.4, 1.0]), accept=elbow_down)  # q0 next to the elbow-up answer
    assert res.converged and _wrapped(res.q[1]) < 0
    assert np.abs(_fk2(res.q) - target).max() < 1e-9
    assert len(seen) >= 2 and _wrapped(seen[0][1]) > 0  # the first answer was refused, then another found
    refused = planar2r.ik(target, np.array([0.4, 1.0]), accept=lambda qa: False, max_restarts=3)
    assert refused.status == "rejected" and not refused.converged


def test_accept_that_raises_is_reported_once(planar2r):
    calls = []

    def broken(qa):
        calls.append(1)
        raise RuntimeError("collision checker offline")

    with pytest.raises(SolverInputError) as info:
        planar2r.ik(planar2r.fk(np.array([0.4, 1.1])), accept=broken)
    message = str(info.value)
    assert "accept" in message and "collision checker offline" in message and "q = [" in message
    assert "\n" not in message and len(calls) == 1


BAD = [
    ({"rest": [0.1]}, "rest: expected 2 joint values"),
    ({"rest": [0.1, float("nan")]}, "rest"),
    ({"locked": {"elbow": 0.1}}, "locked: 'elbow' is not a joint of 'planar2r'; joints: theta1, theta2"),
    ({"locked": {"theta1": "a"}}, "locked: theta1: expected a finite number"),
    ({"locked": 3}, "locked: expected {joint name: value}"),
    ({"locked": {"theta1": 0.1}, "method": "newton"}, "locked: needs method='dls'"),
    ({"max_step": 0}, "max_step: expected a positive number"),
    ({"max_step": -1.0}, "max_step: expected a positive number"),
    ({"rest_weight": 0}, "rest_weight: expected a positive finite number"),
    ({"limit_margin": 1}, "limit_margin: expected True or False"),
    ({"secondary_evals": -1}, "secondary_evals: expected an integer"),
    ({"accept": 3}, "accept: expected a function"),
    ({"accept": lambda q: "yes"}, "accept: expected True or False"),
]


@pytest.mark.parametrize("changes, expected", BAD, ids=[str(i) for i in range(len(BAD))])
def test_bad_requests_are_one_line_errors(planar2r, changes, expected):
    with pytest.raises(SolverInputError) as info:
        planar2r.ik(planar2r.fk(np.array([0.4, 1.1])), **changes)
    assert expected in str(info.value) and "\n" not in str(info.value)


def test_limits_are_checked_for_rest_and_locked():
    """Robots with limits: a rest posture or a locked value outside them is refused (the 2R arm's
    joints are continuous, so this uses the Panda's limits through the packing alone)."""
    from generated import panda

    robot = panda.robot
    inside = 0.5 * (robot.lower + robot.upper)
    outside = inside.copy()
    outside[3] = 0.5  # panda_joint4 stays below -0.0698
    with pytest.raises(SolverInputError, match="rest: panda_joint4 = 0.5 is outside its limits"):
        IKOptions(rest=outside).to_arrays(6, robot)
    with pytest.raises(SolverInputError, match=r"locked: panda_joint6 = -1 is outside its limits \[-0.0175"):
        IKOptions(locked={"panda_joint6": -1.0}).to_arrays(6, robot)
    params, iparams = IKOptions(rest=inside, locked={"panda_joint7": 0.3}, max_step=0.5).to_arrays(6, robot)
    assert iparams[7] == codes.SEC_REST | codes.SEC_LOCKED | codes.SEC_MAX_STEP
    assert params[10 + 7 + 6] == 1.0 and params[10 + 14 + 6] == 0.3  # the lock mask and value of joint 7
    # panda_joint7 has a free-joint closed form (the other six joints' family): its start is kept
    assert iparams[6] & codes.AID_CLOSED_FORM
    for locked in ({"panda_joint1": 0.3}, {"panda_joint7": 0.3, "panda_joint6": 1.0}):  # no family / two joints
        assert not IKOptions(locked=locked).to_arrays(6, robot)[1][6] & codes.AID_CLOSED_FORM


def test_new_options_from_many_threads(planar2r):
    rng = np.random.default_rng(8)
    problems = [(planar2r.fk(planar2r.random_q(rng)), planar2r.random_q(rng)) for _ in range(12)]
    kinds = [{"locked": {"theta2": 0.7}}, {"max_step": 1.0}, {"rest": [0.2, 0.3]},
             {"accept": lambda q: bool(q[1] > 0)}]

    def key(res):
        return res.q.tobytes(), res.status, res.iterations

    alone = [[key(planar2r.ik(T, q0, **kw)) for T, q0 in problems] for kw in kinds]
    errors, results = [], {}

    def work(t):
        try:
            kw = kinds[t % len(kinds)]
            results[t] = [key(planar2r.ik(T, q0, **kw)) for T, q0 in problems]
        except Exception as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for t, got in results.items():
        assert got == alone[t % len(kinds)]


@pytest.mark.slow
def test_rest_keeps_the_task_and_lowers_the_rest_distance_planar3r():
    from generated import planar3r

    robot = planar3r.robot
    rng = np.random.default_rng(11)
    rest = np.array([0.5, 0.5, 0.5])
    plain_d, rest_d, long_d = [], [], []
    for k in range(200):
        target = robot.fk(robot.random_q(rng))
        q0 = robot.random_q(rng)
        a = robot.ik(target, q0, seed=k)
        b = robot.ik(target, q0, seed=k, rest=rest)  # the default: the pull inside the loop, no refinement
        c = robot.ik(target, q0, seed=k, rest=rest, secondary_evals=60)  # the same answer, then refined
        assert a.converged and b.converged and c.converged
        assert np.abs(_fk3(b.q) - target).max() < 1e-10 and np.abs(_fk3(c.q) - target).max() < 1e-10
        plain_d.append(np.linalg.norm(_wrapped(a.q - rest)))
        rest_d.append(np.linalg.norm(_wrapped(b.q - rest)))
        long_d.append(np.linalg.norm(_wrapped(c.q - rest)))
    assert np.mean(rest_d) < 0.9 * np.mean(plain_d)
    assert np.mean(long_d) < 0.85 * np.mean(plain_d)
    assert all(r <= p + 1e-9 for r, p in zip(long_d, rest_d))  # the refinement only ever lowers the cost


@pytest.mark.slow
def test_rest_and_margin_on_the_panda_keep_the_task():
    """200 Panda problems: rest= and limit_margin= answers meet tol by an independent FK (a numpy
    modified-DH product), and lower the mean rest distance / raise the mean smallest margin."""
    from generated import panda

    robot = panda.robot
    dh = [(0, 0, 0.333), (0, -np.pi / 2, 0), (0, np.pi / 2, 0.316), (0.0825, np.pi / 2, 0),
          (-0.0825, -np.pi / 2, 0.384), (0, np.pi / 2, 0), (0.088, np.pi / 2, 0)]

    def fk(q):
        T = np.eye(4)
        for (a, al, d), th in zip(dh, q):
            ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
            T = T @ np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d],
                              [0, 0, 0, 1]])
        tool = np.eye(4)
        tool[2, 3] = 0.107
        return T @ tool

    rng = np.random.default_rng(12)
    rest = 0.5 * (robot.lower + robot.upper)
    d = {"plain": [], "rest": [], "margin": []}
    m = {"plain": [], "rest": [], "margin": []}
    for k in range(200):
        target = robot.fk(robot.random_q(rng))
        q0 = robot.random_q(rng)
        for label, kw in (("plain", {}), ("rest", {"rest": rest}), ("margin", {"limit_margin": True})):
            res = robot.ik(target, q0, seed=k, tol=1e-10, **kw)
            F = fk(res.q)
            assert res.converged and robot.within_limits(res.q)
            assert np.linalg.norm(F[:3, 3] - target[:3, 3]) < 1e-9 and np.abs(F[:3, :3] - target[:3, :3]).max() < 1e-9
            d[label].append(np.linalg.norm(res.q - rest))
            m[label].append(np.min(np.minimum(res.q - robot.lower, robot.upper - res.q)))
    assert np.mean(d["rest"]) < np.mean(d["plain"])
    assert np.mean(m["margin"]) > np.mean(m["plain"])
