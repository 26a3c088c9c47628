"""What a solve returns: IKResult (one problem), BatchResult (N problems), PathResult (a path).

Not converging is a result (``converged`` False, with the closest q found and its error), never
an exception. The loop reports each problem as an info vector: [status code, iterations,
restarts, error, position_error, orientation_error, history rows, spare].
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ikgen.runtime import codes, layout

STATUS_NAMES = codes.STATUS_NAMES
_CONVERGED = float(codes.CONVERGED)  # the info vector's status, as the float ik reads it back
_STATUS_BY_CODE = {float(code): name for code, name in enumerate(codes.STATUS_NAMES)}
# all_at's return value (layout.py): the count, then the flags
_COUNT_MASK = (1 << layout.ALL_COUNT_BITS) - 1
_COMPLETE, _SINGULAR, _CLOSED_FORM = layout.ALL_COMPLETE, layout.ALL_SINGULAR, layout.ALL_CLOSED_FORM
_CANDIDATES_SHIFT = layout.ALL_CANDIDATES_SHIFT
_PACKED = object()  # AllSolutions._branches of a packed result not read yet
_new = object.__new__


class IKResult:
    """One IK answer.

    q: (n,) joint values (rad or m). converged: the final FK matches the target within tol
    (every |error component| < tol for vector tasks; position and rotation error norms < tol for
    pose tasks) and q is within the joint limits. error: that measure at q (m or rad);
    position_error / orientation_error: its parts for pose tasks. status: one of
    converged, max_iter, singular, stalled, out_of_limits, nonfinite, timeout, beyond_max_step (every
    answer found moved a joint farther than IKOptions.max_step), rejected (the accept hook refused
    every answer). iterations,
    restarts: what the solve took. history: (k, n) iterates and history_error: (k,) their
    errors, when requested (else None).

    The fields other than q and the history are read from the loop's info list when asked for:
    a control loop reads one or two of them, and converting all of them up front would be a
    noticeable part of a solve. ``IKResult.from_fields`` builds one from named values."""

    __slots__ = ("q", "_info", "history", "history_error")

    def __init__(self, q, info, history=None, history_error=None):
        """q: (n,); info: the loop's info vector as a list (see the module docstring)."""
        self.q = q
        self._info = info
        self.history = history
        self.history_error = history_error

    @classmethod
    def from_fields(cls, q, converged, status, iterations, restarts, error, position_error, orientation_error,
                    history=None, history_error=None) -> IKResult:
        """An IKResult from its fields; status must be one of STATUS_NAMES and agree with converged."""
        if status not in codes.STATUS_NAMES or bool(converged) != (status == "converged"):
            raise ValueError(f"IKResult: status {status!r} with converged={converged!r}")
        info = [float(codes.STATUS_NAMES.index(status)), iterations, restarts, error, position_error,
                orientation_error]
        return cls(q, info, history, history_error)

    @property
    def converged(self) -> bool:
        return self._info[0] == _CONVERGED

    @property
    def status(self) -> str:
        return _STATUS_BY_CODE[self._info[0]]

    @property
    def iterations(self) -> int:
        return int(self._info[1])

    @property
    def restarts(self) -> int:
        return int(self._info[2])

    @property
    def error(self) -> float:
        return self._info[3]

    @property
    def position_error(self) -> float:
        return self._info[4]

    @property
    def orientation_error(self) -> float:
        return self._info[5]

    def __repr__(self):
        return (f"IKResult(q={self.q!r}, converged={self.converged}, status={self.status!r}, "
                f"iterations={self.iterations}, restarts={self.restarts}, error={self.error!r}, "
                f"position_error={self.position_error!r}, orientation_error={self.orientation_error!r})")

    def to_dict(self) -> dict:
        """The fields as JSON-ready Python values (history included when present)."""
        out = {"q": [float(v) for v in self.q], "converged": bool(self.converged), "status": self.status,
               "iterations": int(self.iterations), "restarts": int(self.restarts), "error": float(self.error),
               "position_error": float(self.position_error), "orientation_error": float(self.orientation_error)}
        if self.history is not None:
            out["history"] = self.history.tolist()
            out["history_error"] = self.history_error.tolist()
        return out


@dataclass
class BatchResult:
    """Answers to N problems. q: (N, n) joint values; status: (N,) int64 status codes (indices
    into STATUS_NAMES; ``status_names`` spells them); iterations, restarts: (N,) int64;
    error, position_error, orientation_error: (N,) float64 (as in IKResult)."""

    q: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    restarts: np.ndarray
    error: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray

    @classmethod
    def from_info(cls, q, info, **extra):
        """The result of the loop's (N, n) answers and (N, 8) info rows (extra: further fields)."""
        return cls(q=q, status=info[:, 0].astype(np.int64), iterations=info[:, 1].astype(np.int64),
                   restarts=info[:, 2].astype(np.int64), error=info[:, 3].copy(),
                   position_error=info[:, 4].copy(), orientation_error=info[:, 5].copy(), **extra)

    @property
    def converged(self) -> np.ndarray:
        """(N,) bool."""
        return self.status == codes.CONVERGED

    @property
    def status_names(self) -> list:
        return [codes.STATUS_NAMES[s] for s in self.status]


@dataclass
class PathResult(BatchResult):
    """A solved trajectory: the BatchResult fields plus ``jumps``, the indices of the steps where
    continuity could not be kept (see :meth:`Robot.ik_path`)."""

    jumps: list = field(default_factory=list)

    @property
    def continuous(self) -> bool:
        """No jumps and every step converged."""
        return not self.jumps and bool(self.converged.all())


class AllSolutions:
    """Every answer ``Robot.ik_all`` found for one target, as arrays and as a sequence.

    q: (k, n) the answers, nearest q0 first (``distance``), or in lexicographic order of q without
    q0. error, position_error, orientation_error: (k,) their errors (as in IKResult); iterations:
    (k,) the loop's iterations to confirm each; exact: (k,) bool, the answer came from an exact
    closed-form root (False for sampled ones); distance: (k,) the distance to q0 in the metric
    asked for (0 without q0); singular_answer: (k,) bool, the Jacobian loses rank there.
    complete: the method guarantees these are all the answers within the limits (a classified
    closed form, no singular answer); False for sampling. singular: some answer is singular (a
    continuum of answers meets the target there: the ones returned are representatives).
    method: "closed_form:<family>", "sampling" or "free_joint:<name>". branches: (k, 3) int8
    branch signs (shoulder, elbow, wrist; +1 / -1) where the closed form defines them, else None;
    labels: the same as words per answer (see docs/ik_all.md). candidates: the number of
    candidates the method confirmed or polished.

    ``len()``, indexing and iteration give IKResult objects (made when asked for): code written
    for a list of IKResult keeps working, and a caller that wants only the arrays pays nothing
    for them. A result of the compiled call (``packed``) keeps the one array that call filled and
    makes the per-answer arrays and the flags from it when first read (q is a view of it)."""

    __slots__ = ("q", "_m", "_fields", "_branches", "_packed", "_count", "_code", "_source")

    def __init__(self, q, meta, complete, singular, method, branches=None, candidates=0):
        """q: (k, n); meta: (k, 8) as ``all_solutions_core`` writes it; branches: None, or
        (label, g, target) for the signs label(g, target, q) (k, 3), made when first read (target:
        the call's own copy, as the caller may reuse its array for the next target)."""
        self.q = q
        self._m = meta
        self._fields = (complete, singular, method, candidates)
        self._branches = branches
        self._packed = None
        self._count = q.shape[0]

    @classmethod
    def packed(cls, packed, code, source):
        """The result of one compiled call (all_at): packed (rows, n) holds q in its first k rows,
        then meta (k, 8) and the target's 16 entries (all_solutions_core.finish_at, read as rows of n:
        at least k + (8 k + 16) / n of them), code is the call's return value (the count k and the
        flags, layout.ALL_COUNT_BITS ...), source what the settings know of their method
        (all_solutions._Source: the dof, the method's name with and without the closed form,
        whether it is exact, the branch function and geometry)."""
        self = _new(cls)
        k = self._count = code & _COUNT_MASK
        self.q = packed[:k]  # a view: the answers are the first k rows
        self._m = self._fields = None
        self._branches = _PACKED
        self._packed = packed
        self._code = code
        self._source = source
        return self

    @property
    def _meta(self) -> np.ndarray:
        """(k, 8): per answer, what all_solutions_core writes (distance, error, exact, iterations,
        singular, distinct index, position and orientation error)."""
        meta = self._m
        if meta is None:
            k, n = self._count, self._source.dof
            meta = self._m = self._packed.reshape(-1)[k * n:k * (n + 8)].reshape(k, 8)
        return meta

    def _flags(self) -> tuple:
        """(complete, singular, method, candidates)."""
        fields = self._fields
        if fields is None:
            code, source = self._code, self._source
            closed = (code & _CLOSED_FORM) != 0
            fields = self._fields = (closed and (code & _COMPLETE) != 0 and source.exact,
                                     (code & _SINGULAR) != 0, source.method if closed else source.other,
                                     code >> _CANDIDATES_SHIFT)
        return fields

    @property
    def complete(self) -> bool:
        return self._flags()[0]

    @property
    def singular(self) -> bool:
        return self._flags()[1]

    @property
    def method(self) -> str:
        return self._flags()[2]

    @property
    def candidates(self) -> int:
        return self._flags()[3]

    @property
    def branches(self):
        """(k, 3) int8 branch signs (shoulder, elbow, wrist), or None (ikgen.runtime.branches)."""
        branches = self._branches
        if branches is _PACKED:
            source = self._source
            branches = None
            if source.label is not None and (self._code & _CLOSED_FORM) != 0:
                o = self._count * (source.dof + 8)
                branches = (source.label, source.geometry, self._packed.reshape(-1)[o:o + 16].reshape(4, 4))
            self._branches = branches
        if type(branches) is tuple:
            label, g, target = branches
            branches = self._branches = label(g, target, self.q)
        return branches

    def __len__(self):
        return self._count

    def __bool__(self):
        return self._count > 0

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        row = self._meta[i]
        return IKResult(self.q[i], [_CONVERGED, float(row[3]), 0.0, float(row[1]), float(row[6]), float(row[7])])

    def __iter__(self):
        q, rows = self.q, self._meta.tolist()  # the meta rows as Python floats at once, not per field
        for k in range(self._count):
            row = rows[k]
            yield IKResult(q[k], [_CONVERGED, row[3], 0.0, row[1], row[6], row[7]])

    def __repr__(self):
        return (f"AllSolutions({len(self)} answers, complete={self.complete}, singular={self.singular}, "
                f"method={self.method!r})")

    @property
    def distance(self) -> np.ndarray:
        return self._meta[:, 0]

    @property
    def error(self) -> np.ndarray:
        return self._meta[:, 1]

    @property
    def exact(self) -> np.ndarray:
        return self._meta[:, 2] == 1.0

    @property
    def iterations(self) -> np.ndarray:
        return self._meta[:, 3].astype(np.int64)

    @property
    def singular_answer(self) -> np.ndarray:
        return self._meta[:, 4] == 1.0

    @property
    def position_error(self) -> np.ndarray:
        return self._meta[:, 6]

    @property
    def orientation_error(self) -> np.ndarray:
        return self._meta[:, 7]

    @property
    def labels(self):
        """Per answer, (shoulder, elbow, wrist) as words, or None where no closed form defines them."""
        if self.branches is None:
            return None
        words = (("right", "left"), ("down", "up"), ("noflip", "flip"))
        return [tuple(words[j][int(b[j] > 0)] for j in range(3)) for b in self.branches]

    def to_dict(self) -> dict:
        """JSON-ready: the answers (as IKResult.to_dict) and the set's flags."""
        labels = self.labels
        out = {"complete": bool(self.complete), "singular": bool(self.singular), "method": self.method,
               "solutions": [r.to_dict() for r in self]}
        if labels is not None:
            for entry, label in zip(out["solutions"], labels):
                entry["branch"] = dict(zip(("shoulder", "elbow", "wrist"), label))
        return out
