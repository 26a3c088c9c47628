"""IKOptions: the settings of a solve, validated once and packed into the loop's arrays.

Every solve method (``Robot.ik``, ``ik_batch``, ``ik_path``, ``ik_all``) and the CLI take one
``IKOptions``; keyword arguments are a shorthand for ``IKOptions.replace``. The object is frozen
and hashable, so a robot memoises its packed arrays by it: a control loop that solves with the
same options every time validates and packs them once. The defaults live here and nowhere else.

Plain Python and numpy (no numba): a robot on a compiled twin starts without it.
"""
from __future__ import annotations

import dataclasses
import decimal
import math
import numbers

import numpy as np

from ikgen._text import clip, short_repr
from ikgen.errors import SolverInputError, did_you_mean
from ikgen.runtime import codes
from ikgen.runtime.choice import choice_flags, choice_values
from ikgen.runtime.free_solutions import lockable
from ikgen.runtime.inputs import as_float_array

METHODS = {"newton": codes.NEWTON, "dls": codes.DLS}
FRAMES = {"base": 0, "tool": 1}
MAX_ITER = 10_000_000        # iteration budgets beyond this are a typo (and overflow int64 if huge)
MAX_HISTORY_ROWS = 1_000_000  # history=True allocates max_iter + max_restarts + 1 rows up front
DEFAULT_MAX_ITER = {"newton": 100, "dls": 5000}
DEFAULT_MAX_RESTARTS = {"newton": 0, "dls": 500}


SEED_RANGE = (-2**63, 2**63 - 1)  # an int64; a negative seed is its two's complement (seed mod 2**64)
MAX_ATTEMPTS = 100_000


def is_real(value) -> bool:
    """A real number that is not a bool (True is not a tolerance)."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def is_int(value) -> bool:
    """An integer that is not a bool."""
    if type(value) is int:  # the common case, without the numbers ABC's check
        return True
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


# -- numeric options: every number a solve takes is checked and converted here, exactly once ------------
def as_real(value) -> float | None:
    """value as a float, or None when it is no real number: a bool, a string, None, a complex, or
    an int / Fraction beyond the float range. A Fraction, a Decimal and numpy scalars convert
    with one correct rounding, so the same value in any of these types gives the same float."""
    if type(value) is float:  # the common case, without the numbers ABC's check
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, decimal.Decimal)):
        return None
    try:
        return float(value)
    except (OverflowError, ValueError, TypeError):  # 10**400, Fraction(10**400), Decimal("sNaN")
        return None


def positive_real(name: str, value, expected: str = "a positive finite number", finite: bool = True) -> float:
    """value as a float > 0 (and finite unless ``finite`` is False), else a SolverInputError
    "name: expected <expected>, found <value>"."""
    x = as_real(value)
    if x is None or not x > 0 or (finite and not math.isfinite(x)):  # NaN fails x > 0
        raise SolverInputError(f"{name}: expected {expected}, found {short_repr(value)}")
    return x


def bounded_int(name: str, value, low: int, high: int, expected: str | None = None) -> int:
    """value as a Python int in [low, high] (a numpy integer is fine; a bool or a float is not)."""
    if not is_int(value) or not low <= int(value) <= high:
        raise SolverInputError(f"{name}: expected {expected or f'an integer from {low} to {high}'}, "
                               f"found {short_repr(value)}")
    return int(value)


def check_seed(seed, name: str = "seed") -> int:
    """A seed: an int64 (negative ones are valid: the loop reads a seed as seed mod 2**64)."""
    return bounded_int(name, seed, *SEED_RANGE, expected="an integer (64-bit)")


def offset_seed(seed: int, k: int) -> int:
    """seed + k wrapped to an int64, as the batch kernel computes problem k's seed."""
    return (seed + k - SEED_RANGE[0]) % 2**64 + SEED_RANGE[0]


def seed_rng(seed: int) -> np.random.Generator:
    """numpy's Generator for a checked seed (numpy takes no negative seeds: seed mod 2**64); the
    same stream as ``np.random.default_rng(seed)`` for seed >= 0."""
    return np.random.default_rng(check_seed(seed) % 2**64)


def check_threads(threads, limit: int) -> int | None:
    """ik_batch's thread count: None (all) or an integer from 1 to ``limit``."""
    return None if threads is None else bounded_int("threads", threads, 1, limit)


def check_max_step(max_step) -> float:
    """ik_path's jump threshold (rad or m): a positive number (inf: report restarts only)."""
    return positive_real("max_step", max_step, "a positive number", finite=False)


def check_attempts(attempts) -> int:
    """ik_all's number of random starts."""
    return bounded_int("attempts", attempts, 1, MAX_ATTEMPTS)


def check_distinct_tol(distinct_tol) -> float:
    """ik_all's distinctness threshold: a finite number >= 0 (rad or m)."""
    x = as_real(distinct_tol)
    if x is None or not (math.isfinite(x) and x >= 0):
        raise SolverInputError(f"distinct_tol: expected a non-negative finite number, found {short_repr(distinct_tol)}")
    return x


def _locked_pairs(locked) -> tuple:
    """locked as a tuple of (joint name, float value) pairs: from a dict or an iterable of pairs."""
    items = locked.items() if isinstance(locked, dict) else locked
    try:
        pairs = [tuple(item) for item in items]
    except TypeError:
        raise SolverInputError(f"locked: expected {{joint name: value}}, found {short_repr(locked)}") from None
    out = []
    for pair in pairs:
        if len(pair) != 2 or not isinstance(pair[0], str):
            raise SolverInputError(f"locked: expected {{joint name: value}}, found {short_repr(locked)}")
        value = as_real(pair[1])
        if value is None or not math.isfinite(value):
            raise SolverInputError(f"locked: {clip(pair[0], 60)}: expected a finite number, found {short_repr(pair[1])}")
        out.append((pair[0], value))
    names = [name for name, _ in out]
    if len(set(names)) != len(names):
        raise SolverInputError(f"locked: a joint is named twice ({', '.join(names)})")
    return tuple(out)


def free_joint_locked(robot, locked) -> bool:
    """Is ``locked`` one joint of ``robot`` whose locking leaves a chain with a closed form
    (the module's FREE_JOINTS)?"""
    if robot is None or len(locked) != 1:
        return False
    return locked[0][0] in lockable(robot)


def _numpy_all_finite(values) -> bool:
    return bool(np.isfinite(values).all())


def _frozen(value):
    """A nested list of floats as nested tuples (hashable; np.asarray gives the shape back)."""
    return tuple(_frozen(v) for v in value) if isinstance(value, list) else value


DEFAULT_SECONDARY_EVALS = 20  # the refinement's budget when limit_margin asks for it


@dataclasses.dataclass(frozen=True, slots=True, kw_only=True)
class IKOptions:
    """How to solve fk(q) = target. Every field is validated when the object is made, and each
    number converted once: any real type (int, float, Fraction, Decimal, numpy scalars) becomes
    one float, any integer type one int; bools, strings, NaN, inf and ints beyond the range are
    refused naming the field, so equal values of any type give equal options and answers.

    method: "dls" (damped least squares) or "newton" (the lecture: q += J^-1 dmu).
    tol: on every |dmu_i| (vector tasks) or on the position (m) and rotation (rad) error norms
    (pose tasks). max_iter: total iterations over all starts (None: newton 100, dls 5000).
    max_restarts: restarts after a failed start (None: newton 0, dls 500): the start table's next
    nearest rows, then random draws within limits, reproducible through seed (a 64-bit integer;
    a negative one is valid and read mod 2**64).
    weights: None or (m,) non-negative per-component weights, 0 masks a component (stored as a
    tuple of floats; the length is checked against the robot's task when packed for it).
    frame: "base" or "tool", the frame of the pose error (and of the weights).
    DLS tuning: damping is lambda0 in lambda = lambda0 * mu * |W e|^2 / 2 (mu doubles while the
    error grows); step_max caps each joint's move per iteration (rad or m); attempt_iter is the
    iterations one start may take before a restart.
    timeout: None or a wall-time budget in seconds for the restarts (None: iterations only).
    start_table (dls): start from the nearest entry of the module's table of precomputed
    configurations (START_Q) when its pose is nearer the target than q0's, and restart from the
    next nearest before random draws; False: the first start is always q0. Either way an iterate
    that passes a limit of a joint whose limits span a full turn (module.WRAPS) moves a turn back
    inside rather than stopping at the limit: the same pose, within the limits.
    closed_form (dls, full-pose targets): arms with a closed-form IK (module.CLOSED_FORM, e.g. the
    UR family) start from its exact answer nearest q0 within the limits; a 7-joint arm with a
    free-joint closed form (module.FREE_JOINTS) from the answer of its six other joints with one
    joint at its locked value (or, nothing locked, at q0's value); False: numeric starts only.
    history: keep every iterate (``IKResult.history``).

    Which answer (``ikgen.runtime.choice``, docs/redundancy.md); checked against the robot when
    packed for it:
    rest: None or (n,) a posture within the limits: a redundant arm with a free-joint closed form
    starts from its answer nearest it, the DLS steps of the first starts are damped toward it
    (they drift toward it along the answers they approach), and once the task is met
    null-space steps of the Jacobian may pull the answer further toward it without leaving the
    task (secondary_evals; the answer still meets tol).
    rest_weight: the weight of the rest term against the limit-margin term (> 0).
    limit_margin: the same null-space refinement keeps joints away from their limits (raises the
    smallest distance of a joint to a limit, relative to its range).
    secondary_evals: the FK + Jacobian evaluations the null-space refinement may use (0: none);
    None: 20 when limit_margin is set, else 0 (the pull inside the loop serves rest alone).
    locked: None or {joint name: value} (stored as a tuple of (name, value) pairs): those joints
    are fixed at exactly that value (within their limits), the others solved; dls only.
    max_step: None or a bound (rad or m) on the largest single-joint move from q0 (continuous
    joints wrapped, locked joints not counted): an answer farther away is refused, the solver
    tries its next start, and status "beyond_max_step" says when every answer it found was."""

    method: str = "dls"
    tol: float = 1e-10
    max_iter: int | None = None
    max_restarts: int | None = None
    seed: int = 0
    weights: tuple | None = None
    frame: str = "base"
    damping: float = 0.1
    step_max: float = 3.0
    attempt_iter: int = 50
    timeout: float | None = None
    start_table: bool = True
    closed_form: bool = True
    history: bool = False
    rest: tuple | None = None
    rest_weight: float = 1.0
    limit_margin: bool = False
    secondary_evals: int | None = None
    locked: tuple | None = None
    max_step: float | None = None
    _hash: int = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self):
        method, frame = self.method, self.frame
        if not isinstance(method, str) or method not in METHODS:
            raise SolverInputError(f"method: {short_repr(method)} is not one of: {', '.join(METHODS)}"
                                   + (did_you_mean(method, METHODS) if isinstance(method, str) else ""))
        if not isinstance(frame, str) or frame not in FRAMES:
            raise SolverInputError(f"frame: {short_repr(frame)} is not one of: {', '.join(FRAMES)}")
        set_field = object.__setattr__  # frozen: the normalised values are written once, here
        for name in ("tol", "damping", "step_max", "rest_weight"):
            set_field(self, name, positive_real(name, getattr(self, name)))
        if self.timeout is not None:
            set_field(self, "timeout", positive_real("timeout", self.timeout, "a positive number of seconds or None"))
        for name in ("max_iter", "max_restarts", "attempt_iter", "secondary_evals"):
            value = getattr(self, name)
            if value is not None or name == "attempt_iter":
                set_field(self, name, bounded_int(name, value, 0, MAX_ITER))
        max_iter, max_restarts = self.resolved_max_iter, self.resolved_max_restarts
        set_field(self, "seed", check_seed(self.seed))
        for name in ("start_table", "closed_form", "history", "limit_margin"):
            value = getattr(self, name)
            if not isinstance(value, (bool, np.bool_)):
                raise SolverInputError(f"{name}: expected True or False, found {short_repr(value)}")
            set_field(self, name, bool(value))
        history = self.history
        if history and max_iter + max_restarts + 1 > MAX_HISTORY_ROWS:
            raise SolverInputError(f"history: max_iter + max_restarts is {max_iter + max_restarts}; at most "
                                   f"{MAX_HISTORY_ROWS - 1} with history=True (lower max_iter)")
        weights = self.weights
        if weights is not None:
            weights = _frozen(as_float_array(weights, "weights", _numpy_all_finite).tolist())
        set_field(self, "weights", weights)
        if self.rest is not None:
            set_field(self, "rest", tuple(as_float_array(self.rest, "rest", _numpy_all_finite).reshape(-1).tolist()))
        if self.max_step is not None:
            set_field(self, "max_step", positive_real("max_step", self.max_step,
                                                      "a positive number (rad or m) or None"))
        if self.locked is not None:
            set_field(self, "locked", _locked_pairs(self.locked))
            if self.locked and method != "dls":
                raise SolverInputError("locked: needs method='dls' (the Newton step solves for every joint)")
        set_field(self, "_hash", hash(self._values()))

    def _values(self) -> tuple:
        return tuple(getattr(self, name) for name in OPTION_NAMES)

    def __hash__(self):
        return self._hash  # computed once: the hash is what a robot's memo looks up on every solve

    def __reduce__(self):  # the cached hash is per process (str hashes are salted): rebuild it
        return (_from_dict, (self.as_dict(),))

    @property
    def resolved_max_iter(self) -> int:
        """max_iter, or the method's default when it is None."""
        return DEFAULT_MAX_ITER.get(self.method, 0) if self.max_iter is None else self.max_iter

    @property
    def resolved_max_restarts(self) -> int:
        """max_restarts, or the method's default when it is None."""
        return DEFAULT_MAX_RESTARTS.get(self.method, 0) if self.max_restarts is None else self.max_restarts

    @property
    def resolved_secondary_evals(self) -> int:
        """secondary_evals, or its default when it is None: 20 with limit_margin (the margin is
        lowered by the refinement only), else 0 (rest is pulled toward inside the loop)."""
        if self.secondary_evals is not None:
            return self.secondary_evals
        return DEFAULT_SECONDARY_EVALS if self.limit_margin else 0

    def as_dict(self) -> dict:
        """The fields as keyword arguments (``IKOptions(**o.as_dict()) == o``)."""
        return {name: getattr(self, name) for name in OPTION_NAMES}

    def replace(self, **changes) -> IKOptions:
        """A validated copy with ``changes`` applied; an unknown name is refused with a suggestion."""
        for name in changes:
            if name not in OPTION_NAMES:
                raise unknown_option(name, "IKOptions")
        return self._with(changes)

    def _with(self, changes: dict) -> IKOptions:
        """A validated copy with ``changes`` (names already checked): the fields as keywords, then
        ``changes`` over them (dataclasses.replace does the same, with a slower walk over the fields)."""
        values = {name: getattr(self, name) for name in OPTION_NAMES}
        values.update(changes)
        return IKOptions(**values)

    def to_arrays(self, task_dim: int, robot=None) -> tuple[np.ndarray, np.ndarray]:
        """(params, iparams) for the jitted loop (see ikgen.runtime.loop): params = [tol, damping,
        step_max, timeout or 0, unit task weights (task_dim)]; iparams = [method, max_iter,
        max_restarts, seed, frame, attempt_iter, aid bits]. The weights are unit here: the robot
        writes its checked weights into params[4:4 + task_dim] (``Robot.packed_options``). With
        answer-choice options (rest, limit_margin, locked, max_step), which are checked against
        ``robot`` here, params continues with their values and iparams with [bits, 0]
        (``ikgen.runtime.choice``)."""
        params = np.concatenate([[self.tol, self.damping, self.step_max, self.timeout or 0.0], np.ones(task_dim)])
        # a 6-joint closed form's answers move every joint; a 7-joint arm with one joint locked may
        # have one of the other six (its module's FREE_JOINTS)
        closed_form = self.closed_form and (not self.locked or free_joint_locked(robot, self.locked))
        iparams = [METHODS[self.method], self.resolved_max_iter, self.resolved_max_restarts, self.seed,
                   FRAMES[self.frame], self.attempt_iter,
                   codes.AID_WRAP_TURNS | (codes.AID_START_TABLE if self.start_table else 0)
                   | (codes.AID_CLOSED_FORM if closed_form else 0)]
        flags = choice_flags(self)
        if flags:  # the answer-choice values follow the weights (runtime/choice.py)
            params = np.concatenate([params, choice_values(self, robot)])
            iparams += [flags, 0]
        return params, np.array(iparams, dtype=np.int64)


OPTION_NAMES = tuple(f.name for f in dataclasses.fields(IKOptions) if f.init)
DEFAULT_OPTIONS = IKOptions()


def _from_dict(values: dict) -> IKOptions:
    return IKOptions(**values)


def unknown_option(name: str, caller: str, accepted=OPTION_NAMES) -> SolverInputError:
    """The error for a keyword that ``caller`` does not take: one line, with the nearest name."""
    return SolverInputError(f"{clip(name)}: not an option of {caller}{did_you_mean(name, accepted)}; "
                            f"options: {', '.join(accepted)}")


def keyword_items(changes: dict) -> tuple:
    """The keywords of a call as a memo key: ((name, type, value), ...). The type is part of the
    key because equal values of different types are different requests: True == 1 == 1.0, but
    max_iter=True and seed=3.0 are refused while max_iter=1 and seed=3 are not. A numpy array, a
    list or a dict (rest=, weights=, locked=) enters by its contents as they are now (``_content``),
    so a call that passes the same posture array each time finds its packed options."""
    return tuple((name, type(value), _content(value)) for name, value in changes.items())


def _content(value):
    """value itself, or for an array, a list, a tuple or a dict a hashable copy of its contents now,
    with each element's type (so (True, 1) is not the key of (1.0, 1.0): one is refused, the other
    not)."""
    if isinstance(value, np.ndarray):  # (an object array's bytes are references: no key)
        return value if value.dtype.hasobject else (value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, (list, tuple)):
        return tuple((type(v), _content(v)) for v in value)
    if isinstance(value, dict):
        return tuple((type(k), k, type(v), _content(v)) for k, v in value.items())
    return value


def merged(options, changes: dict, caller: str, accepted=OPTION_NAMES) -> IKOptions:
    """``options`` (None: the defaults) with the keyword shorthand ``changes`` applied, checking
    that ``caller`` takes each keyword."""
    if options is None:
        options = DEFAULT_OPTIONS
    elif not isinstance(options, IKOptions):
        raise SolverInputError(f"options: expected an IKOptions, found {short_repr(options)}")
    for name in changes:
        if name not in accepted:
            raise unknown_option(name, caller, accepted)
    return options._with(changes) if changes else options
