"""One Robot called from many threads at once: every caller gets exactly the answer of the same
call made alone (q bits, status, iterations, restarts, errors), for ik (also with a lock whose
value changes each call), ik_path, ik_all, the Solver / ik_into forms, fk and jacobian, with
reachable and unreachable targets mixed."""
from __future__ import annotations

import sys
import threading

import numpy as np
import pytest

from ikgen import IKOptions

THREADS = 8
CALLS_PER_THREAD = 150
QUICK = IKOptions(max_iter=300, max_restarts=5)  # unreachable targets give up after 300 iterations


def _key(result):
    """Everything a solve answers, exactly (floats by their hex form, so inf and nan compare too)."""
    return (result.q.tobytes(), result.status, result.iterations, result.restarts, float(result.error).hex(),
            float(result.position_error).hex(), float(result.orientation_error).hex())


def _batch_key(batch):
    return (batch.q.tobytes(), batch.status.tobytes(), batch.iterations.tobytes(), batch.restarts.tobytes(),
            batch.error.tobytes(), getattr(batch, "jumps", None))


def _unreachable(robot, rng):
    if robot.task == "pose":
        T = robot.fk(robot.random_q(rng))
        T[:3, 3] += [4.0, -3.0, 2.0]  # metres beyond the arm's reach
        return T
    return np.array([3.0, 0.5]) * (1.0 + rng.random())  # beyond the planar arm's reach of 2


def _calls(robot, rng, count):
    """(name, function) pairs: each function makes one call and returns a hashable answer."""
    solver = robot.solver(QUICK)
    calls = []
    for k in range(count):
        q0 = robot.random_q(rng)
        target = robot.fk(robot.random_q(rng)) if k % 2 else _unreachable(robot, rng)
        kind = k % 8
        if kind == 0:
            calls.append(("ik", lambda t=target, q=q0: _key(robot.ik(t, q, options=QUICK))))
        elif kind == 1:
            calls.append(("ik keywords", lambda t=target, q=q0: _key(robot.ik(t, q0=q, max_iter=300, max_restarts=5))))
        elif kind == 2:
            path = np.array([target, robot.fk(robot.random_q(rng)), target])
            calls.append(("ik_path", lambda p=path, q=q0: _batch_key(robot.ik_path(p, q, options=QUICK))))
        elif kind == 3:
            calls.append(("ik_all", lambda t=target: tuple(_key(r) for r in robot.ik_all(t, attempts=3, max_iter=60))))
        elif kind == 4:
            def into(t=target, q=q0):
                out = np.empty(robot.dof)
                status = robot.ik_into(t, q, out, options=QUICK)
                return status, out.tobytes()
            calls.append(("ik_into", into))
        elif kind == 5:
            calls.append(("solver", lambda t=target, q=q0: _key(solver(t, q))))
        elif kind == 6:  # a lock whose value changes call by call (the packed options shared, values copied in)
            name, value = robot.joint_names[-1], float(q0[-1])
            calls.append(("ik locked", lambda t=target, q=q0, lock={name: value}: _key(
                robot.ik(t, q, max_iter=300, max_restarts=5, locked=lock))))
        else:
            calls.append(("fk, jacobian", lambda q=q0: (robot.fk(q).tobytes(), robot.jacobian(q).tobytes())))
    return calls


@pytest.mark.parametrize("name", ["planar2r", pytest.param("ur5", marks=pytest.mark.slow)])
def test_one_robot_called_from_eight_threads_answers_as_serial_calls(name, request):
    robot = request.getfixturevalue(name)
    rng = np.random.default_rng(11)
    per_thread = [_calls(robot, rng, CALLS_PER_THREAD) for _ in range(THREADS)]
    expected = [[call() for _, call in calls] for calls in per_thread]  # one after another, alone
    answers = [[None] * CALLS_PER_THREAD for _ in range(THREADS)]
    errors = []
    start = threading.Barrier(THREADS)

    def run(i):
        try:
            start.wait()
            for j, (_, call) in enumerate(per_thread[i]):
                answers[i][j] = call()
        except BaseException as exc:  # noqa: BLE001 - reported by the main thread
            errors.append(exc)

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as the interpreter allows
    try:
        threads = [threading.Thread(target=run, args=(i,)) for i in range(THREADS)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(interval)
    assert not errors, errors
    wrong = [(per_thread[i][j][0], i, j) for i in range(THREADS) for j in range(CALLS_PER_THREAD)
             if answers[i][j] != expected[i][j]]
    assert not wrong, f"{len(wrong)} answers differ from the serial run, e.g. {wrong[:5]}"
