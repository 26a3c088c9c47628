"""The control-loop forms: robot.ik_into, robot.solver(...) (call and into), fk_into and
jacobian_into answer exactly what ik / fk / jacobian answer, refuse an output array they cannot
write in place, and refuse bad targets and starts with ik's messages."""
from __future__ import annotations

import numpy as np
import pytest

from ikgen import IKOptions, SolverInputError
from ikgen.runtime.codes import STATUS_NAMES

QUICK = IKOptions(max_iter=300, max_restarts=5)


def _problems(robot, rng, count=12):
    out = []
    for k in range(count):
        target = robot.fk(robot.random_q(rng))
        if k % 3 == 0:  # out of reach
            if robot.task == "pose":
                target[:3, 3] += 3.0
            else:
                target = target * 5.0
        out.append((target, robot.random_q(rng)))
    return out


def _same(a, b):
    assert a.q.tobytes() == b.q.tobytes()
    assert (a.status, a.iterations, a.restarts) == (b.status, b.iterations, b.restarts)
    assert float(a.error).hex() == float(b.error).hex()
    assert float(a.position_error).hex() == float(b.position_error).hex()
    assert float(a.orientation_error).hex() == float(b.orientation_error).hex()


@pytest.mark.parametrize("name", ["planar2r", pytest.param("ur5", marks=pytest.mark.slow)])
def test_ik_into_and_solver_answer_what_ik_answers_bit_for_bit(name, request, rng):
    robot = request.getfixturevalue(name)
    solver = robot.solver(QUICK)
    for target, q0 in _problems(robot, rng):
        ref = robot.ik(target, q0, options=QUICK)
        _same(solver(target, q0), ref)
        _same(solver.solve(target.tolist(), q0.tolist()), ref)  # any accepted form
        out = np.full(robot.dof, np.nan)
        r = solver(target, q0, q_out=out)
        assert r.q is out
        _same(r, ref)
        out = np.empty(robot.dof)
        status = robot.ik_into(target, q0, out, options=QUICK)
        assert STATUS_NAMES[status] == ref.status and out.tobytes() == ref.q.tobytes()
        assert solver.into(target, q0, out) == status and out.tobytes() == ref.q.tobytes()
        q = q0.copy()  # in place: q0 is q_out
        assert solver.into(target, q, q) == status and q.tobytes() == ref.q.tobytes()
    target, q0 = _problems(robot, rng, 1)[0]
    ref = robot.ik(target, q0)
    out = np.empty(robot.dof)
    assert STATUS_NAMES[robot.ik_into(target, q0, out)] == ref.status and out.tobytes() == ref.q.tobytes()
    _same(robot.solver()(target), robot.ik(target))  # q0 None: the default start
    _same(robot.solver(tol=1e-9, max_iter=200)(target, q0), robot.ik(target, q0, tol=1e-9, max_iter=200))


def test_a_position_only_target_and_history_through_the_solver(ur5, rng):
    p = ur5.fk(ur5.random_q(rng))[:3, 3]
    q0 = ur5.random_q(rng)
    out = np.empty(6)
    ref = ur5.ik(p, q0)
    assert STATUS_NAMES[ur5.ik_into(p, q0, out)] == ref.status and out.tobytes() == ref.q.tobytes()
    traced = ur5.solver(history=True)(ur5.fk(ur5.random_q(rng)), q0)
    again = ur5.ik(ur5.fk(ur5.random_q(np.random.default_rng(0))), q0, history=True)
    assert traced.history is not None and again.history is not None
    with pytest.raises(SolverInputError, match="^history: "):
        ur5.solver(history=True).into(p, q0, out)


@pytest.mark.parametrize("bad, found", [
    (np.empty(5), "float64 array of shape (5,)"),
    (np.empty(6, dtype=np.float32), "float32 array of shape (6,)"),
    (np.empty(12)[::2], "non-contiguous float64 array of shape (6,)"),
    (np.empty((1, 6)), "float64 array of shape (1, 6)"),
    ([0.0] * 6, "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"),
    (None, "None"),
])
def test_q_out_that_cannot_be_written_in_place_is_refused(ur5, bad, found):
    T = ur5.fk(ur5.default_q0)
    expected = f"q_out: expected a writeable C-contiguous float64 array of shape (6,), found a {found}" \
        if isinstance(bad, np.ndarray) else f"q_out: expected a writeable C-contiguous float64 array of shape (6,), found {found}"
    calls = [lambda: ur5.ik_into(T, None, bad), lambda: ur5.solver().into(T, None, bad)]
    if bad is not None:  # solver(...) without q_out allocates q
        calls.append(lambda: ur5.solver()(T, None, q_out=bad))
    for call in calls:
        with pytest.raises(SolverInputError) as info:
            call()
        assert str(info.value) == expected


def test_a_read_only_q_out_is_refused(ur5):
    out = np.empty(6)
    out.flags.writeable = False
    with pytest.raises(SolverInputError, match=r"found a read-only float64 array of shape \(6,\)$"):
        ur5.ik_into(ur5.fk(ur5.default_q0), None, out)


def _bad_rotation():
    T = np.eye(4)
    T[0, 0] = 2.0
    return T


def _nan_target():
    T = np.eye(4)
    T[1, 3] = np.nan
    return T


@pytest.mark.parametrize("target, q0", [
    (_nan_target(), None),
    (_bad_rotation(), None),
    (np.eye(3), None),
    (np.zeros((4, 4)), None),
    (np.eye(4).tolist(), np.array([0.0, np.nan, 0.0, 0.0, 0.0, 0.0])),
    (np.eye(4), np.array([0.0, np.nan, 0.0, 0.0, 0.0, 0.0])),
    (np.eye(4), np.array([0.0, 0.0, 0.0, 0.0, 0.0, 100.0])),
    (np.eye(4), np.zeros(7)),
    (np.eye(4), "abc"),
])
def test_bad_targets_and_starts_get_the_messages_of_ik(ur5, target, q0):
    with pytest.raises(SolverInputError) as reference:
        ur5.ik(target, q0)
    expected = str(reference.value)
    calls = [lambda: ur5.ik_into(target, q0, np.empty(6)), lambda: ur5.solver()(target, q0),
             lambda: ur5.solver().into(target, q0, np.empty(6))]
    if isinstance(q0, np.ndarray) and q0.shape == (6,):
        inplace = q0.copy()
        calls.append(lambda: ur5.ik_into(target, inplace, inplace))  # q_out is q0
    for call in calls:
        with pytest.raises(SolverInputError) as info:
            call()
        assert str(info.value) == expected


def test_planar_bad_target_messages_match_ik(planar2r):
    for target in (np.array([np.inf, 0.0]), np.zeros(3), np.zeros((2, 1))):
        with pytest.raises(SolverInputError) as reference:
            planar2r.ik(target)
        with pytest.raises(SolverInputError) as info:
            planar2r.ik_into(target, None, np.empty(2))
        assert str(info.value) == str(reference.value)


@pytest.mark.parametrize("name", ["planar2r", pytest.param("ur5", marks=pytest.mark.slow)])
def test_fk_into_and_jacobian_into_write_what_fk_and_jacobian_return(name, request, rng):
    robot = request.getfixturevalue(name)
    T = np.empty(robot.fk(robot.default_q0).shape)
    J = np.empty((robot.task_dim, robot.dof))
    for _ in range(5):
        q = robot.random_q(rng)
        assert robot.fk_into(q, T) is T and T.tobytes() == robot.fk(q).tobytes()
        assert robot.jacobian_into(q.tolist(), J) is J and J.tobytes() == robot.jacobian(q).tobytes()
    with pytest.raises(SolverInputError, match="^out: expected a writeable C-contiguous float64 array"):
        robot.fk_into(robot.default_q0, np.empty(T.shape, dtype=np.float32))
    with pytest.raises(SolverInputError, match="^out: expected a writeable C-contiguous float64 array"):
        robot.jacobian_into(robot.default_q0, np.empty(J.shape[::-1]).T)
    with pytest.raises(SolverInputError, match="^q: every entry must be finite"):
        robot.fk_into(np.full(robot.dof, np.nan), T)


@pytest.mark.parametrize("choice", [{}, {"rest": (0.4, 1.2), "max_step": 3.0}], ids=["plain", "answer-choice"])
def test_the_facade_entry_answers_what_solve_into_answers(planar2r, rng, choice):
    """robot.ik goes through the module's solve_at (the solver's arrays by address, of any
    length: the answer-choice options pack more); its answer and info vector are those of the
    generated solve_into given the same arrays, bit for bit, and fk / jacobian (through
    fk_if_finite / jacobian_if_finite) those of the plain kernels."""
    robot, module = planar2r, planar2r.module
    options = QUICK.replace(**choice)
    solver = robot.solver(options)
    for target, q0 in _problems(robot, rng):
        res = solver(target, q0)
        assert robot._solve_at is not None and solver._solve_at is not None
        target_arr, params, iparams = robot.prepare(target, options=options)
        assert params.shape[0] > 4 + robot.task_dim if choice else params.shape[0] == 4 + robot.task_dim
        ws, q_out = np.full(module.WORKSPACE_SIZE, np.nan), np.full(robot.dof, np.nan)
        module.solve_into(target_arr, q0, params, iparams, q_out, ws, np.empty((0, robot.dof + 1)))
        assert res.q.tobytes() == q_out.tobytes()
        assert np.array(res._info).tobytes() == ws[:8].tobytes()
        ws_at = np.full(module.WORKSPACE_SIZE, np.nan)
        q_at = np.full(robot.dof, np.nan)
        status = module.solve_at(target_arr, q0, q_at, params.ctypes.data, params.shape[0], iparams.ctypes.data,
                                 iparams.shape[0], ws_at.ctypes.data)
        assert status == int(ws[0]) and q_at.tobytes() == q_out.tobytes() and ws_at[:8].tobytes() == ws[:8].tobytes()
        q = robot.random_q(rng)
        F, J = np.empty(robot.task_dim), np.empty((robot.task_dim, robot.dof))
        module.fk(q, F)
        module.jacobian(q, J)
        assert robot.fk(q).tobytes() == F.tobytes() and robot.jacobian(q).tobytes() == J.tobytes()
    out = np.full(robot.task_dim, 7.0)
    assert not module.fk_if_finite(np.array([0.1, np.nan]), out) and np.all(out == 7.0)
    assert not module.jacobian_if_finite(np.array([np.inf, 0.1]), np.empty((robot.task_dim, robot.dof)))
    with pytest.raises(SolverInputError, match="finite"):
        robot.fk(np.array([0.1, np.nan]))


def test_a_solver_keeps_its_packed_arrays_when_its_attributes_are_rebound(planar2r, rng):
    """solve_at reads the solver's params and iparams by address: rebinding the public attributes
    must neither free that memory nor change the answer."""
    import gc

    solver = planar2r.solver(QUICK)
    target, q0 = _problems(planar2r, rng, 2)[1]
    ref = solver(target, q0)
    solver.params, solver.iparams = solver.params.copy(), solver.iparams.copy()
    gc.collect()
    np.empty(4096)  # reuse freed memory if any was freed
    _same(solver(target, q0), ref)


@pytest.mark.slow  # compiles a small kernel of its own
def test_arrays_at_an_address_in_python_and_compiled():
    import numba

    from ikgen.runtime._numba_ext import floats_at, ints_at

    a, b = np.arange(12.0), np.arange(7, dtype=np.int64)

    @numba.njit
    def read(pa, pb, rows):
        x, m, y = floats_at(pa, 12), floats_at(pa, (rows, 3)), ints_at(pb, 7)
        x[0] = -1.0
        return m[1, 2] + y[6] + floats_at(pa, (0, 4)).shape[0]

    assert read(a.ctypes.data, b.ctypes.data, 4) == 11.0 and a[0] == -1.0
    view = floats_at(a.ctypes.data, (4, 3))
    view[3, 2] = 42.0
    assert a[11] == 42.0 and ints_at(b.ctypes.data, 7)[6] == 6 and floats_at(a.ctypes.data, (0, 4)).shape == (0, 4)
