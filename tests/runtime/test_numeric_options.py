"""Every numeric option, given any odd value, is either used as the number it is (converted to a
float or an int exactly once, the same answer as the plain float or int) or refused with a
one-line SolverInputError naming the option; never an OverflowError, a raw numpy error or a
silent reinterpretation. Through IKOptions, the check functions of ik_batch / ik_path / ik_all,
the keyword shorthand of every solve method and the CLI flags."""
from __future__ import annotations

import decimal
import math
from fractions import Fraction

import numpy as np
import pytest

from ikgen import cli
from ikgen.errors import SolverInputError
from ikgen.runtime import options as opt
from ikgen.runtime.options import IKOptions
from tests.helpers import ROOT

REFUSED = object()
INF = float("inf")

# label -> the odd value; every value is tried on every option
ODD = {
    "fraction": Fraction(1, 8),
    "tiny-fraction": Fraction(1, 10 ** 10),
    "decimal": decimal.Decimal("0.125"),
    "decimal-snan": decimal.Decimal("sNaN"),
    "decimal-inf": decimal.Decimal("Infinity"),
    "float32": np.float32(0.125),
    "int": 1,
    "np-int64": np.int64(1),
    "np-uint64-max": np.uint64(2 ** 64 - 1),
    "int-70-bits": 2 ** 70,
    "int-beyond-float": 10 ** 400,
    "fraction-beyond-float": Fraction(10 ** 400, 3),
    "zero": 0,
    "half": 1.5,
    "negative": -1,
    "negative-float": -0.5,
    "inf": 1e400,
    "nan": float("nan"),
    "bool": True,
    "np-bool": np.True_,
    "string": "1",
    "none": None,
    "complex": 1 + 0j,
    "array": np.array(1.0),
}


def as_float(value):
    """The float a real number means (None when it is not one within the float range)."""
    if isinstance(value, (bool, np.bool_, str, complex, np.ndarray)) or value is None:
        return None
    try:
        return float(value)
    except (OverflowError, ValueError):
        return None


def integer(value):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        return None
    return int(value)


def real_rule(low_open=True, allow_inf=False, allow_none=False):
    """Expected value of a real option: positive (or non-negative) floats, inf only if allowed."""
    def rule(value):
        if value is None:
            return None if allow_none else REFUSED
        x = as_float(value)
        if x is None or math.isnan(x) or (math.isinf(x) and not allow_inf) or x < 0 or (low_open and x == 0):
            return REFUSED
        return x
    return rule


def int_rule(low, high, allow_none=False):
    def rule(value):
        if value is None:
            return None if allow_none else REFUSED
        k = integer(value)
        return k if k is not None and low <= k <= high else REFUSED
    return rule


FIELD_RULES = {
    "tol": real_rule(), "damping": real_rule(), "step_max": real_rule(),
    "timeout": real_rule(allow_none=True),
    "max_iter": int_rule(0, opt.MAX_ITER, allow_none=True), "max_restarts": int_rule(0, opt.MAX_ITER, allow_none=True),
    "attempt_iter": int_rule(0, opt.MAX_ITER), "seed": int_rule(-2 ** 63, 2 ** 63 - 1),
}
CHECK_RULES = {  # the options of one method, outside IKOptions: (check function, rule)
    "threads": (lambda v: opt.check_threads(v, 2), int_rule(1, 2, allow_none=True)),
    "max_step": (opt.check_max_step, real_rule(allow_inf=True)),
    "attempts": (opt.check_attempts, int_rule(1, opt.MAX_ATTEMPTS)),
    "distinct_tol": (opt.check_distinct_tol, real_rule(low_open=False)),
}
FIELD_CASES = [(name, label) for name in FIELD_RULES for label in ODD]
CHECK_CASES = [(name, label) for name in CHECK_RULES for label in ODD]


def assert_refused(info, name):
    message = str(info.value)
    assert message.startswith(f"{name}: "), message
    assert "\n" not in message and len(message) < 300, message


def assert_same_number(got, expected):
    assert type(got) is type(expected), (got, expected)  # a float stays a float, an int an int
    assert got == expected or (got is None and expected is None)


@pytest.mark.parametrize("name,label", FIELD_CASES, ids=[f"{n}-{v}" for n, v in FIELD_CASES])
def test_an_options_field_takes_the_number_or_refuses_it(name, label):
    value, expected = ODD[label], FIELD_RULES[name](ODD[label])
    if expected is REFUSED:
        with pytest.raises(SolverInputError) as info:
            IKOptions(**{name: value})
        assert_refused(info, name)
        return
    options = IKOptions(**{name: value})
    assert_same_number(getattr(options, name), expected)
    plain = IKOptions(**{name: expected})
    assert options == plain and hash(options) == hash(plain)  # one memo entry, one packed array
    assert all(np.array_equal(a, b) for a, b in zip(options.to_arrays(2), plain.to_arrays(2)))


@pytest.mark.parametrize("name,label", CHECK_CASES, ids=[f"{n}-{v}" for n, v in CHECK_CASES])
def test_a_method_option_takes_the_number_or_refuses_it(name, label):
    check, rule = CHECK_RULES[name]
    value, expected = ODD[label], rule(ODD[label])
    if expected is REFUSED:
        with pytest.raises(SolverInputError) as info:
            check(value)
        assert_refused(info, name)
    else:
        assert_same_number(check(value), expected)


def test_fractions_and_decimals_convert_with_one_rounding():
    assert IKOptions(tol=Fraction(1, 10 ** 10)).tol == 1e-10
    assert IKOptions(tol=decimal.Decimal("1e-10")).tol == 1e-10
    assert IKOptions(damping=Fraction(1, 10)).damping == 0.1
    assert IKOptions(seed=np.int64(-4)).seed == -4 and type(IKOptions(seed=np.int64(-4)).seed) is int


# -- through the solve methods' keyword shorthand --------------------------------------------------------
TARGET, Q0 = [1.2, 0.7], [0.3, 0.2]
IK_VALUES = ["fraction", "tiny-fraction", "decimal", "float32", "np-int64", "int-beyond-float", "zero", "negative",
             "inf", "nan", "bool", "string", "none", "half"]
IK_CASES = [(name, label) for name in FIELD_RULES for label in IK_VALUES]


def same_result(a, b):
    return (np.array_equal(a.q, b.q) and a.status == b.status and a.iterations == b.iterations
            and a.restarts == b.restarts and a.error == b.error)


@pytest.mark.parametrize("name,label", IK_CASES, ids=[f"{n}-{v}" for n, v in IK_CASES])
def test_ik_keywords_give_the_plain_numbers_answer(planar2r, name, label):
    value, expected = ODD[label], FIELD_RULES[name](ODD[label])
    extra = ({} if name in ("max_iter", "max_restarts") else  # timeout: no restarts, so no clock in the answer
             {"max_iter": 400, "max_restarts": 0 if name == "timeout" else 3})
    if expected is REFUSED:
        with pytest.raises(SolverInputError) as info:
            planar2r.ik(TARGET, Q0, **extra, **{name: value})
        assert_refused(info, name)
        return
    got = planar2r.ik(TARGET, Q0, **extra, **{name: value})
    assert same_result(got, planar2r.ik(TARGET, Q0, **extra, **{name: expected}))


PATH = np.array([[1.5, 0.0], [1.5, 0.05], [1.45, 0.1]])
PATH_VALUES = ["tiny-fraction", "decimal", "np-int64", "int-beyond-float", "inf", "nan", "negative", "string"]


@pytest.mark.parametrize("label", PATH_VALUES)
def test_ik_path_max_step_and_tol(planar2r, label):
    value = ODD[label]
    for name, rule in (("max_step", CHECK_RULES["max_step"][1]), ("tol", FIELD_RULES["tol"])):
        expected = rule(value)
        if expected is REFUSED:
            with pytest.raises(SolverInputError) as info:
                planar2r.ik_path(PATH, [0.5, -1.0], **{name: value})
            assert_refused(info, name)
        else:
            a = planar2r.ik_path(PATH, [0.5, -1.0], **{name: value})
            b = planar2r.ik_path(PATH, [0.5, -1.0], **{name: expected})
            assert np.array_equal(a.q, b.q) and a.jumps == b.jumps


ALL_VALUES = ["tiny-fraction", "decimal", "np-int64", "int-70-bits", "int-beyond-float", "zero", "negative", "nan",
              "inf", "bool", "string", "none"]


@pytest.mark.parametrize("label", ALL_VALUES)
def test_ik_all_options(planar2r, label):
    value = ODD[label]
    rules = {"attempts": CHECK_RULES["attempts"][1], "distinct_tol": CHECK_RULES["distinct_tol"][1],
             "tol": FIELD_RULES["tol"], "seed": FIELD_RULES["seed"], "max_iter": FIELD_RULES["max_iter"]}
    for name, rule in rules.items():
        expected = rule(value)
        if expected is REFUSED:
            with pytest.raises(SolverInputError) as info:
                planar2r.ik_all([1.0, 1.0], **{name: value})
            assert_refused(info, name)
        else:
            a = planar2r.ik_all([1.0, 1.0], **{name: value})
            b = planar2r.ik_all([1.0, 1.0], **{name: expected})
            assert [s.q.tolist() for s in a] == [s.q.tolist() for s in b]


def test_negative_and_extreme_seeds_are_valid_everywhere(planar2r):
    """A seed is any int64: the loop reads it mod 2**64, and so do ik_all's numpy starts and the
    seeds ik_path and ik_batch derive per problem (seed + k wraps, it does not overflow)."""
    assert len(planar2r.ik_all([1.0, 1.0], seed=-1)) == 2
    assert len(planar2r.ik_all([1.0, 1.0], seed=2 ** 63 - 1)) == 2
    assert np.array_equal(opt.seed_rng(-1).random(3), np.random.default_rng(2 ** 64 - 1).random(3))
    assert np.array_equal(opt.seed_rng(7).random(3), np.random.default_rng(7).random(3))
    far = np.array([[1.0, 1.0], [5.0, 5.0], [1.0, 1.1]])  # the unreachable step restarts with seed + 1
    path = planar2r.ik_path(far, [0.5, 0.5], seed=2 ** 63 - 1, max_restarts=2)
    assert 1 in path.jumps
    assert opt.offset_seed(2 ** 63 - 1, 1) == -2 ** 63 and opt.offset_seed(-1, 1) == 0


@pytest.mark.slow
@pytest.mark.parametrize("label", ["np-int64", "int", "zero", "negative", "int-70-bits", "half", "bool", "string"])
def test_ik_batch_threads_and_seed(planar2r, label):
    value = ODD[label]
    targets = np.array([[1.0, 1.0], [1.2, 0.4]])
    import numba

    expected = int_rule(1, numba.config.NUMBA_NUM_THREADS)(value)
    if expected is REFUSED:
        with pytest.raises(SolverInputError) as info:
            planar2r.ik_batch(targets, threads=value)
        assert_refused(info, "threads")
    else:
        a, b = planar2r.ik_batch(targets, threads=value), planar2r.ik_batch(targets, threads=expected)
        assert np.array_equal(a.q, b.q)
    seed_expected = FIELD_RULES["seed"](value)
    if seed_expected is REFUSED:
        with pytest.raises(SolverInputError) as info:
            planar2r.ik_batch(targets, seed=value)
        assert_refused(info, "seed")
    else:
        a, b = planar2r.ik_batch(targets, seed=value), planar2r.ik_batch(targets, seed=seed_expected)
        assert np.array_equal(a.q, b.q)


# -- through the CLI flags --------------------------------------------------------------------------------
CLI_BAD = [
    ("--seed", "1.5", "argument --seed: invalid int"), ("--seed", "9" * 25, "--seed: expected an integer (64-bit)"),
    ("--max-iter", "99999999999999999999999", "--max-iter: expected an integer from 0 to"),
    ("--max-iter", "-1", "--max-iter: expected an integer"), ("--restarts", "-3", "--restarts: expected an integer"),
    ("--tol", "0", "--tol: expected a positive finite number"), ("--tol", "nan", "--tol: expected a positive finite"),
    ("--tol", "1e400", "--tol: expected a positive finite"), ("--tol", "-1e-9", "--tol: expected a positive"),
    ("--timeout", "-1", "--timeout: expected a positive number of seconds"),
    ("--timeout", "nan", "--timeout: expected a positive number"), ("--timeout", "0", "--timeout: expected a positive"),
    ("--attempts", "0", "--attempts: expected an integer from 1 to 100000"),
    ("--attempts", "9" * 30, "--attempts: expected an integer from 1 to 100000"),
    ("--attempts", "-2", "--attempts: expected an integer"),
    ("--max-iter", "9" * 5000, "argument --max-iter: invalid int value: '999"),  # beyond int()'s digit limit
    ("--seed", "9" * 4000, "--seed: expected an integer (64-bit), found 999"),
]


def run_cli(capsys, monkeypatch, *words):
    monkeypatch.chdir(ROOT)
    code = cli.main(list(words))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("flag,value,expected", CLI_BAD, ids=[f"{f}={v[:8]}" for f, v, _ in CLI_BAD])
@pytest.mark.parametrize("all_", [False, True], ids=["one", "all"])
def test_a_bad_number_flag_is_one_line_exit_2(capsys, monkeypatch, flag, value, expected, all_):
    words = ["solve", "generated/planar2r.py", "--target", "1", "1", flag, value] + (["--all"] if all_ else [])
    code, out, err = run_cli(capsys, monkeypatch, *words)
    assert code == 2 and out == "", (out, err)
    assert err.splitlines() == [err.strip()] and err.startswith("ikgen: error: " + expected), err
    assert len(err) < 300, err


@pytest.mark.parametrize("flag,value,option,expected", [
    ("--seed", "-1", "seed", -1), ("--tol", "1/4", "tol", 0.25), ("--timeout", "1/2", "timeout", 0.5),
    ("--max-iter", "0", "max_iter", 0), ("--restarts", "0", "max_restarts", 0)])
def test_accepted_flags_are_the_api_numbers(capsys, monkeypatch, flag, value, option, expected):
    from ikgen.cli.solve import options_from_args

    args = cli.parser().parse_args(["solve", "x.yaml", "--target", "1", "1", flag, value])
    assert_same_number(getattr(options_from_args(args), option), expected)
    code, out, err = run_cli(capsys, monkeypatch, "solve", "generated/planar2r.py", "--target", "1", "1", flag, value,
                             "--json")
    assert code in (0, 1) and err == "", err


@pytest.mark.parametrize("words,expected", [
    (["--samples", "0"], "--samples: expected a positive integer"),
    (["--samples", "9" * 20], "--samples: at most 10000000"),
    (["--samples", "9" * 4000], "--samples: at most 10000000"),
    (["--seed", "9" * 25], "--seed: expected an integer (64-bit)"),
    (["--seed", "x"], "argument --seed: invalid int"),
])
def test_workspace_number_flags(capsys, monkeypatch, tmp_path, words, expected):
    code, out, err = run_cli(capsys, monkeypatch, "workspace", "generated/planar2r.py", "--out",
                             str(tmp_path / "w.png"), "--quiet", *words)
    assert code == 2 and out == ""
    assert err.splitlines() == [err.strip()] and err.startswith("ikgen: error: " + expected), err


@pytest.mark.parametrize("name,good,bad", [("max_iter", 1, True), ("seed", 3, 3.0), ("max_restarts", 0, False),
                                           ("tol", decimal.Decimal("0.125"), decimal.Decimal("sNaN")),
                                           ("tol", decimal.Decimal("0.125"), np.int64(1))])
def test_a_remembered_keyword_does_not_let_an_equal_value_of_another_type_through(planar2r, name, good, bad):
    """ik remembers its last keywords and memoises packed options; True == 1 and 3.0 == 3, yet a
    bool max_iter and a float seed are refused even right after the int was accepted."""
    for _ in range(2):  # the second time through the remembered keywords and the memo
        planar2r.ik(TARGET, Q0, **{name: good})
        if FIELD_RULES[name](bad) is REFUSED:
            with pytest.raises(SolverInputError) as info:
                planar2r.ik(TARGET, Q0, **{name: bad})
            assert_refused(info, name)
        else:
            assert same_result(planar2r.ik(TARGET, Q0, **{name: bad}), planar2r.ik(TARGET, Q0, **{name: float(bad)}))
    planar2r.ik(TARGET, Q0, **{name: good})
    assert planar2r.packed_options(**{name: good})  # the memo holds the good one...
    if FIELD_RULES[name](bad) is REFUSED:
        with pytest.raises(SolverInputError):
            planar2r.packed_options(**{name: bad})  # ...and does not answer for the bad one
