"""Every public helper of a Robot refuses a bad argument with one SolverInputError line that
names the argument: never a raw numpy / numba error, a silently reinterpreted value (bools,
None, strings read as numbers) or a segfault. Table-driven over the planar 2R arm (the fast
subset's one compiled solver)."""
from __future__ import annotations

import numpy as np
import pytest

from ikgen.errors import SolverInputError
from ikgen.runtime.options import IKOptions


def _read_only(shape):
    a = np.zeros(shape)
    a.flags.writeable = False
    return a


# values no (2,) joint vector or (2,) target may be: (id, value)
BAD_VECTORS = [
    ("string", "ab"), ("bytes", b"ab"), ("none", None), ("dict", {"a": 1.0}), ("set", {1.0, 2.0}),
    ("bool-array", np.array([True, False])), ("bools-in-list", [True, 0.1]), ("complex", [1j, 0.0]),
    ("object-array", np.array([0.1, "x"], dtype=object)), ("too-short", [0.1]), ("matrix", [[0.1, 0.2]]),
    ("scalar", 0.5), ("nan", [np.nan, 0.0]), ("inf", [0.0, -np.inf]), ("int-beyond-float", [10 ** 400, 0]),
    ("generator", "generator"),
]
# (id, callable of the robot and the bad value, the argument the message names)
VECTOR_ARGS = [
    ("within_limits", lambda r, v: r.within_limits(v), "q"),
    ("fk", lambda r, v: r.fk(v), "q"),
    ("jacobian", lambda r, v: r.jacobian(v), "q"),
    ("points", lambda r, v: r.points(v), "q"),
    ("fk_into", lambda r, v: r.fk_into(v, np.empty(2)), "q"),
    ("jacobian_into", lambda r, v: r.jacobian_into(v, np.empty((2, 2))), "q"),
    ("ik-target", lambda r, v: r.ik(v), "target"),
    ("ik-q0", lambda r, v: r.ik([1.0, 1.0], v) if v is not None else r.ik([1.0, 1.0], "none"), "q0"),
    ("ik_into-target", lambda r, v: r.ik_into(v, None, np.empty(2)), "target"),
    ("ik_into-q0", lambda r, v: r.ik_into([1.0, 1.0], v if v is not None else "none", np.empty(2)), "q0"),
    ("solver-target", lambda r, v: r.solver()(v), "target"),
    ("solver.into-target", lambda r, v: r.solver().into(v, None, np.empty(2)), "target"),
    ("prepare", lambda r, v: r.prepare(v), "target"),
    ("ik_all", lambda r, v: r.ik_all(v, attempts=2), "target"),
]


def _value(v):
    return (x for x in (0.1, 0.2)) if isinstance(v, str) and v == "generator" else v


def _refused(call, name):
    with pytest.raises(SolverInputError) as info:
        call()
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{name}: "), message
    return message


@pytest.mark.parametrize("value_id, value", BAD_VECTORS, ids=[b[0] for b in BAD_VECTORS])
@pytest.mark.parametrize("call_id, call, name", VECTOR_ARGS, ids=[a[0] for a in VECTOR_ARGS])
def test_a_bad_vector_argument_is_one_line_naming_it(planar2r, call_id, call, name, value_id, value):
    _refused(lambda: call(planar2r, _value(value)), name)


def test_none_is_not_read_as_nan(planar2r):
    """float64 conversion turns None into NaN: the message says None, not 'not finite'."""
    assert "found None" in _refused(lambda: planar2r.fk(None), "q")
    assert "found None" in _refused(lambda: planar2r.ik(None), "target")


BAD_OUTPUTS = [
    ("read-only", _read_only),
    ("non-contiguous", lambda shape: np.zeros(shape[::-1]).T if len(shape) == 2 else np.zeros(2 * shape[0])[::2]),
    ("float32", lambda shape: np.zeros(shape, np.float32)), ("int64", lambda shape: np.zeros(shape, np.int64)),
    ("list", lambda shape: np.zeros(shape).tolist()), ("wrong-shape", lambda shape: np.zeros(shape[:-1] + (3,))),
    ("bool", lambda shape: np.zeros(shape, bool)),
]
OUTPUT_ARGS = [
    ("fk_into", lambda r, out: r.fk_into([0.1, 0.2], out), (2,), "out"),
    ("jacobian_into", lambda r, out: r.jacobian_into([0.1, 0.2], out), (2, 2), "out"),
    ("ik_into", lambda r, out: r.ik_into([1.0, 1.0], None, out), (2,), "q_out"),
    ("solver", lambda r, out: r.solver()([1.0, 1.0], None, out), (2,), "q_out"),
    ("solver.into", lambda r, out: r.solver().into([1.0, 1.0], None, out), (2,), "q_out"),
]


@pytest.mark.parametrize("out_id, make", BAD_OUTPUTS, ids=[b[0] for b in BAD_OUTPUTS])
@pytest.mark.parametrize("call_id, call, shape, name", OUTPUT_ARGS, ids=[a[0] for a in OUTPUT_ARGS])
def test_an_output_array_the_kernel_cannot_write_is_refused(planar2r, call_id, call, shape, name, out_id, make):
    out = make(shape)
    if isinstance(out, np.ndarray) and out_id == "non-contiguous":
        assert not out.flags.c_contiguous
    _refused(lambda: call(planar2r, out), name)


def test_an_output_overlapping_q_is_refused_and_a_separate_one_is_exact(planar2r):
    """The kernels read q while they write out: fk_into(q, q) would compute y from an
    overwritten x. Refused, for the same array and for views of one buffer."""
    q = np.array([0.3, 0.4])
    _refused(lambda: planar2r.fk_into(q, q), "out")
    buffer = np.array([0.3, 0.4, 0.0, 0.0])
    _refused(lambda: planar2r.fk_into(buffer[:2], buffer[1:3]), "out")
    square = np.zeros((2, 2))
    _refused(lambda: planar2r.jacobian_into(square[0], square), "out")
    out = planar2r.fk_into(buffer[:2], buffer[2:])  # views of one buffer that do not overlap: fine
    assert out.tolist() == [np.cos(0.3) + np.cos(0.7), np.sin(0.3) + np.sin(0.7)]
    own = np.array([0.3, 0.4])
    _refused(lambda: planar2r.fk_into(own[:], own), "out")  # a view of out itself
    _refused(lambda: planar2r.fk_into(memoryview(own), own), "out")  # not an array, out's memory
    _refused(lambda: planar2r.fk_into(np.lib.stride_tricks.as_strided(own), own), "out")
    rows = np.array([[0.3, 0.4], [0.5, 0.6]])
    assert planar2r.fk_into(rows[1], np.empty(2)).tolist() == planar2r.fk(rows[1]).tolist()  # apart: fine


BAD_OPTIONS = [
    ("tol", dict(tol="1e-9")), ("tol", dict(tol=True)), ("tol", dict(tol=float("nan"))), ("tol", dict(tol=1e400)),
    ("max_iter", dict(max_iter=10 ** 30)), ("max_iter", dict(max_iter=2.5)), ("max_iter", dict(max_iter=-1)),
    ("seed", dict(seed=2 ** 64)), ("seed", dict(seed="1")), ("weights", dict(weights="ab")),
    ("weights", dict(weights=[True, True])), ("weights", dict(weights=[np.nan, 1.0])), ("weights", dict(weights=[[1.0, 1.0]])),
    ("weights", dict(weights=[-1.0, 1.0])), ("weights", dict(weights=[0.0, 0.0])), ("method", dict(method="lm")),
    ("foo", dict(foo=1)),
]
OPTION_CALLS = [
    ("solver", lambda r, kw: r.solver(**kw)), ("packed_options", lambda r, kw: r.packed_options(**kw)),
    ("prepare", lambda r, kw: r.prepare([1.0, 1.0], **kw)), ("ik", lambda r, kw: r.ik([1.0, 1.0], **kw)),
]


@pytest.mark.parametrize("name, changes", BAD_OPTIONS, ids=[f"{b[0]}-{i}" for i, b in enumerate(BAD_OPTIONS)])
@pytest.mark.parametrize("call_id, call", OPTION_CALLS, ids=[c[0] for c in OPTION_CALLS])
def test_a_bad_option_is_one_line_naming_it(planar2r, call_id, call, name, changes):
    _refused(lambda: call(planar2r, changes), name)


@pytest.mark.parametrize("options", [{"tol": 1e-9}, "IKOptions()", 3])
def test_options_must_be_an_ikoptions(planar2r, options):
    for call in (planar2r.solver, planar2r.packed_options):
        _refused(lambda: call(options), "options")
    assert planar2r.solver(IKOptions(tol=1e-9)).options.tol == 1e-9


@pytest.mark.parametrize("rng", [5, None, np.random.RandomState(0), "seed"])
def test_random_q_wants_a_generator(planar2r, rng):
    _refused(lambda: planar2r.random_q(rng), "rng")


DOMAIN_ARM = """name: domain_arm
joints: [{name: a, limits: [-1, 1]}, b]
fk: {x: log(a) + cos(b), y: exp(exp(exp(3*b)))}
"""


@pytest.mark.slow  # compiles another robot's kernels
def test_fk_outside_the_expressions_domain_is_refused_not_nan(tmp_path):
    """FK expressions can leave their domain at valid joint values (log of a negative a, a triple
    exp overflowing for b > ~1): fk, jacobian and their into forms refuse those q with one line
    instead of returning NaN or inf (or numba's ZeroDivisionError), and stay exact inside the
    domain; a solve that divides by zero is one line too."""
    import math

    import ikgen

    path = tmp_path / "domain_arm.yaml"
    path.write_text(DOMAIN_ARM)
    robot = ikgen.load(str(path))
    calls = [robot.fk, robot.jacobian, lambda q: robot.fk_into(q, np.empty(2)),
             lambda q: robot.jacobian_into(q, np.empty((2, 2)))]
    fk_calls = [robot.fk, lambda q: robot.fk_into(q, np.empty(2))]
    for q, refusing in (([-0.5, 0.0], fk_calls),      # log(-0.5) is NaN; its derivative -2 is finite
                        ([0.5, 2.0], calls),          # exp(exp(exp(6))) overflows, and its derivative
                        (np.array([0.0, 0.1]), calls)):  # log(0) = -inf, and d/da log(a) = 1/0 raises in numba
        for call in refusing:
            message = _refused(lambda: call(q), "q")
            assert "is not finite at q = " in message
    assert robot.jacobian([-0.5, 0.0])[0, 0] == -2.0
    _refused(lambda: robot.ik([0.1, 10.0]), "q0")  # the default q0 (0, 0) divides by zero: one line
    _refused(lambda: robot.ik_path([[0.1, 10.0]], [0.0, 0.1]), "q0")
    x, y = robot.fk(np.array([0.5, 0.1]))
    assert x == pytest.approx(math.log(0.5) + math.cos(0.1), rel=1e-14)
    assert y == pytest.approx(math.exp(math.exp(math.exp(0.3))), rel=1e-14)
