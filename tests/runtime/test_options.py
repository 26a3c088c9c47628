"""IKOptions: one frozen, hashable, validated settings object that every solve method takes, with
keyword arguments as a shorthand giving the same answers bit for bit."""
from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest

from ikgen.errors import SolverInputError
from ikgen.runtime import codes
from ikgen.runtime.options import DEFAULT_OPTIONS, OPTION_NAMES, IKOptions


def problems(robot, count, seed=5):
    rng = np.random.default_rng(seed)
    return [(robot.fk(robot.random_q(rng)), robot.random_q(rng)) for _ in range(count)]


def same(a, b):
    return (np.array_equal(a.q, b.q) and a.status == b.status and a.iterations == b.iterations
            and a.restarts == b.restarts and a.error == b.error)


def test_options_are_frozen_hashable_and_survive_pickling():
    a, b = IKOptions(tol=1e-9, weights=[1, 0.5]), IKOptions(tol=1e-9, weights=(1.0, 0.5))
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    assert a.weights == (1.0, 0.5)  # normalised: a tuple of floats
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.tol = 1e-3
    copy = pickle.loads(pickle.dumps(a))
    assert copy == a and hash(copy) == hash(a)
    assert IKOptions(**a.as_dict()) == a
    assert IKOptions() == DEFAULT_OPTIONS and IKOptions(tol=1e-9) != DEFAULT_OPTIONS


def test_method_defaults_resolve_in_one_place():
    assert (IKOptions().resolved_max_iter, IKOptions().resolved_max_restarts) == (5000, 500)
    newton = IKOptions(method="newton")
    assert (newton.resolved_max_iter, newton.resolved_max_restarts) == (100, 0)
    assert newton.replace(max_iter=7).resolved_max_iter == 7


def test_to_arrays_packs_the_loop_parameters():
    params, iparams = IKOptions(method="newton", tol=1e-8, seed=-4, frame="tool", damping=0.2, step_max=1.5,
                                attempt_iter=9, timeout=0.5, start_table=False).to_arrays(3)
    assert params.tolist() == [1e-8, 0.2, 1.5, 0.5, 1.0, 1.0, 1.0]
    assert iparams.dtype == np.int64
    assert iparams.tolist() == [codes.NEWTON, 100, 0, -4, 1, 9, codes.AID_WRAP_TURNS | codes.AID_CLOSED_FORM]


BAD = [("method", "newtn"), ("method", None), ("frame", "world"), ("tol", 0), ("tol", True), ("tol", "1e-6"),
       ("damping", -1.0), ("step_max", float("nan")), ("timeout", 0), ("max_iter", -1), ("max_iter", 2.5),
       ("max_restarts", 10 ** 20), ("attempt_iter", None), ("seed", 2 ** 70), ("start_table", "yes"),
       ("closed_form", 1), ("weights", [1.0, float("inf")]), ("weights", "1 1"), ("weights", [1 + 1j]),
       ("history", 1), ("history", "no"), ("tol", 10 ** 400), ("seed", 1.5), ("max_iter", np.float64(3.0)),
       ("weights", [True, True]), ("weights", np.array([1.0, 1.0], dtype=object))]


@pytest.mark.parametrize("name,value", BAD, ids=[f"{n}-{i}" for i, (n, _) in enumerate(BAD)])
def test_a_bad_option_is_refused_naming_it(name, value):
    with pytest.raises(SolverInputError) as info:
        IKOptions(**{name: value})
    assert str(info.value).startswith(name + ":") and "\n" not in str(info.value)
    with pytest.raises(SolverInputError) as again:
        DEFAULT_OPTIONS.replace(**{name: value})  # replace validates the same way
    assert str(again.value) == str(info.value)


def test_history_budget_is_checked_with_the_resolved_iterations():
    with pytest.raises(SolverInputError, match="^history: max_iter"):
        IKOptions(history=True, max_iter=5_000_000)
    assert IKOptions(max_iter=5_000_000).history is False


def test_unknown_keywords_are_refused_with_a_suggestion(planar2r):
    with pytest.raises(SolverInputError) as info:
        planar2r.ik([1.0, 1.0], tols=1e-9)
    message = str(info.value)
    assert message.startswith("tols: not an option of ik (did you mean 'tol'?)") and "\n" not in message
    with pytest.raises(SolverInputError, match="^max_iters: not an option of IKOptions"):
        IKOptions().replace(max_iters=3)
    with pytest.raises(SolverInputError, match="^damping: not an option of ik_all"):
        planar2r.ik_all([1.0, 1.0], damping=0.5)  # ik_all's starts have fixed tuning
    with pytest.raises(SolverInputError, match="^timeout: not an option of ik_path"):
        planar2r.ik_path(np.array([[1.0, 1.0]]), [0.5, 0.5], timeout=1.0)
    with pytest.raises(SolverInputError, match="^options: expected an IKOptions"):
        planar2r.ik([1.0, 1.0], options={"tol": 1e-9})


def test_equal_options_share_one_packed_array(planar2r):
    first = planar2r.packed_options(IKOptions(tol=1e-9, seed=3))
    again = planar2r.packed_options(IKOptions(seed=3, tol=1e-9))
    assert first[0] is again[0] and first[1] is again[1]
    assert planar2r.packed_options(tol=1e-9, seed=3)[0] is first[0]
    assert planar2r.packed_options()[0] is planar2r.packed_options(DEFAULT_OPTIONS)[0]


def test_weights_are_checked_against_the_robot_when_packed(planar2r, ur5):
    with pytest.raises(SolverInputError, match=r"^weights: expected 2 non-negative values \('x', 'y'\)"):
        planar2r.ik([1.0, 1.0], options=IKOptions(weights=(1.0, 1.0, 1.0)))
    with pytest.raises(SolverInputError, match="^weights: at least one"):
        planar2r.ik([1.0, 1.0], weights=[0.0, 0.0])
    with pytest.raises(SolverInputError, match="^weights: at least one"):  # position target: rotation masked
        ur5.ik([0.3, 0.2, 0.4], weights=[0, 0, 0, 1, 1, 1])
    params, _ = ur5.packed_options(weights=(1, 1, 1, 1, 1, 0))
    assert params[4:].tolist() == [1, 1, 1, 1, 1, 0]


@pytest.mark.parametrize("changes", [{}, {"tol": 1e-9}, {"method": "newton", "max_iter": 30},
                                     {"seed": 7, "max_restarts": 3, "max_iter": 300, "damping": 0.3},
                                     {"start_table": False, "closed_form": False, "step_max": 1.0}])
def test_keywords_and_an_options_object_give_the_same_answers(planar2r, ur5, changes):
    options = IKOptions(**changes)
    for robot in (planar2r, ur5):
        for target, q0 in problems(robot, 6):
            by_keywords = robot.ik(target, q0, **changes)
            by_options = robot.ik(target, q0, options=options)
            assert same(by_keywords, by_options), (robot.name, changes)
            assert same(by_options, robot.ik(target.tolist(), q0.tolist(), options=options))  # checked path


def test_weights_changed_in_place_between_calls_are_seen(planar2r):
    """ik remembers the keywords it was last given; an array changed in place since is read again."""
    weights = np.array([1.0, 1.0])
    first = planar2r.ik([1.0, 1.0], [0.3, 0.2], weights=weights)
    weights[1] = 0.0  # y no longer counts
    masked = planar2r.ik([1.0, 1.0], [0.3, 0.2], weights=weights)
    assert same(masked, planar2r.ik([1.0, 1.0], [0.3, 0.2], weights=(1.0, 0.0)))
    assert not same(first, masked)


def test_an_array_keyword_is_packed_once_per_contents(planar2r):
    """A posture or weights array passed as a keyword on every call finds its packed options by
    its contents (no validation or packing per call); the same contents as a list or tuple too."""
    weights = np.array([1.0, 0.5])
    packed = planar2r.packed_options(weights=weights)
    assert planar2r.packed_options(weights=weights)[0] is packed[0]
    assert planar2r.packed_options(weights=weights.copy())[0] is packed[0]  # another array, same values
    assert planar2r.packed_options(weights=[1.0, 0.5])[0] is packed[0]
    weights[1] = 0.25  # changed in place: other contents, other options
    assert planar2r.packed_options(weights=weights)[0] is not packed[0]
    assert planar2r.packed_options(weights=weights)[0][4:].tolist() == [1.0, 0.25]
    # the same values as another dtype are another request (validated on their own)
    assert planar2r.packed_options(weights=np.array([1, 1]))[0][4:].tolist() == [1.0, 1.0]
    # equal values of another type are too: bools stay refused after equal floats were packed
    for form in (tuple, list):
        planar2r.packed_options(weights=form([1.0, 1.0]))
        with pytest.raises(SolverInputError, match="^weights: expected real numbers"):
            planar2r.packed_options(weights=form([True, 1]))


def test_keywords_override_the_options_object(ur5):
    (target, q0), = problems(ur5, 1)
    base = IKOptions(max_iter=40, max_restarts=0, closed_form=False)
    a = ur5.ik(target, q0, options=base, max_iter=3)
    b = ur5.ik(target, q0, options=base.replace(max_iter=3))
    assert same(a, b) and a.iterations <= 3
    kept = ur5.ik(target, q0, options=base, history=True)
    assert kept.history is not None and kept.history.shape[1] == 6 and same(kept, ur5.ik(target, q0, options=base))


@pytest.mark.slow
def test_every_solve_method_takes_options(planar2r, ur5):
    options = IKOptions(tol=1e-9, seed=2, max_iter=200)
    targets = np.array([t for t, _ in problems(ur5, 4)])
    a, b = ur5.ik_batch(targets, options=options), ur5.ik_batch(targets, tol=1e-9, seed=2, max_iter=200)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.status, b.status)
    path = np.array([[1.5, 0.0], [1.5, 0.05], [1.45, 0.1]])
    a, b = planar2r.ik_path(path, [0.5, -1.0], options=options), planar2r.ik_path(path, [0.5, -1.0], tol=1e-9,
                                                                                   seed=2, max_iter=200)
    assert np.array_equal(a.q, b.q) and a.jumps == b.jumps
    a, b = planar2r.ik_all([1.0, 1.0], options=options), planar2r.ik_all([1.0, 1.0], tol=1e-9, seed=2,
                                                                          max_iter=200)
    assert [s.q.tolist() for s in a] == [s.q.tolist() for s in b] and len(a) == 2


def test_option_names_are_the_documented_fields():
    assert OPTION_NAMES == ("method", "tol", "max_iter", "max_restarts", "seed", "weights", "frame", "damping",
                            "step_max", "attempt_iter", "timeout", "start_table", "closed_form", "history", "rest",
                            "rest_weight", "limit_margin", "secondary_evals", "locked", "max_step")
