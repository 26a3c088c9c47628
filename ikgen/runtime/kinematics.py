"""Kinematics: the fk, jacobian and points methods of Robot, and their zero-allocation forms.

A C-contiguous float64 q of (n,) goes as it is to one compiled call that checks it is finite
and evaluates the kernel (the module's ``fk_if_finite`` / ``jacobian_if_finite``); anything
else, or a q that is not finite, is converted and checked by ``inputs.joint_values`` (which
says what is wrong). The kernels are the robot's bound entry points (``_fk``, ``_jacobian``,
``_points``, ``_fk_if_finite``, ``_jacobian_if_finite``, set by Robot: a compiled twin's, or a
jitted module's after their first call).

Vector-task robots (FK expressions) can leave their domain at valid joint values (log of a
negative number, exp(exp(exp(q))) overflowing): their FK, Jacobian and points are checked for
finiteness after the kernel and refused with SolverInputError rather than returned as NaN or inf.
Pose chains are finite by construction (bounded constants, products of sines and cosines).

No numba here (a compiled twin's robot starts without it).
"""
from __future__ import annotations

import numpy as np

from ikgen._text import short_repr
from ikgen.errors import SolverInputError
from ikgen.runtime.bound import check_out
from ikgen.runtime.inputs import joint_values

_ndarray = np.ndarray
_may_share_memory = np.may_share_memory
_empty = np.empty
_F64 = np.dtype(np.float64)  # builtin dtypes are singletons: an identity test is the cheapest check
_VECTOR_STRIDES = (8,)  # a float64 array with these strides is 1-D and C-contiguous
# out.flags.carray: C-contiguous, aligned and writeable in one attribute (each ``out.flags`` read
# builds a flags object); an array that fails it goes to check_out, which says what is wrong


def check_apart(q, out, what: str = "out") -> None:
    """Refuse an output array that overlaps the input q: the kernels read q while they write out,
    so the answer would be computed from half-overwritten joints. Called when ``_may_overlap``
    cannot rule it out: the exact test (numpy's bounds check)."""
    if out is q or _may_share_memory(q, out):
        raise SolverInputError(f"{what}: overlaps q (the kernel reads q while it writes {what}); pass a separate array")


def _may_overlap(q, out) -> bool:
    """False when q and out cannot share memory, by their owners alone: numpy gives a view of an
    array the array that owns the memory as its base, so two arrays whose owners are different
    ndarrays are apart. True (the exact test must run) when they have one owner or when an owner
    is not an ndarray (a buffer object, as_strided's helper), where bases prove nothing; also
    when q is not an ndarray at all (a memoryview of out converts to a view of it)."""
    if type(q) is not _ndarray:
        return True
    q_base = q.base
    out_base = out.base
    if q_base is None and out_base is None:
        return False  # two owners (q is out was tested first)
    if (q_base is not None and type(q_base) is not _ndarray) or (out_base is not None and type(out_base) is not _ndarray):
        return True
    return (q if q_base is None else q_base) is (out if out_base is None else out_base)


def _not_finite(robot, q, what: str) -> SolverInputError:
    return SolverInputError(f"q: the robot's {what} is not finite at q = {short_repr(np.asarray(q).tolist())} (an "
                            "expression overflows or leaves its domain there, e.g. log or sqrt of a negative "
                            "number); choose joint values within the expressions' domain")


class Kinematics:
    """fk, fk_into, jacobian, jacobian_into and points of :class:`~ikgen.runtime.robot.Robot`
    (a base class of it: the attributes used are set by Robot.__init__)."""

    def fk(self, q) -> np.ndarray:
        """Task value at q: T_base_tool (4, 4) for pose robots, mu (m,) otherwise."""
        out = _empty(self._fk_shape)
        try:
            if not (type(q) is _ndarray and q.dtype is _F64 and q.strides == _VECTOR_STRIDES and q.shape == self._q_shape
                    and self._fk_if_finite(q, out)):
                q = joint_values(self, q)
                self._fk(q, out)
        except ZeroDivisionError:  # numba's Python error model raises on 1/0 (e.g. 1/q at q = 0)
            raise _not_finite(self, q, "FK") from None
        if self._vector_task and not self._finite(out):
            raise _not_finite(self, q, "FK")
        return out

    def fk_into(self, q, out) -> np.ndarray:
        """fk(q) written into ``out`` (a writeable C-contiguous float64 array of fk's shape), which
        is returned: nothing is allocated. For control loops::

            T = np.empty((4, 4))
            while running:
                robot.fk_into(read_joints(), T)
        """
        if not (type(out) is _ndarray and out.dtype is _F64 and out.shape == self._fk_shape and out.flags.carray):
            check_out(out, self._fk_shape, "out")
        if out is q or _may_overlap(q, out):
            check_apart(q, out)
        try:
            if not (type(q) is _ndarray and q.dtype is _F64 and q.strides == _VECTOR_STRIDES and q.shape == self._q_shape
                    and self._fk_if_finite(q, out)):
                q = joint_values(self, q)
                self._fk(q, out)
        except ZeroDivisionError:  # numba's Python error model raises on 1/0 (e.g. 1/q at q = 0)
            raise _not_finite(self, q, "FK") from None
        if self._vector_task and not self._finite(out):
            raise _not_finite(self, q, "FK")
        return out

    def jacobian(self, q) -> np.ndarray:
        """(m, n) Jacobian: d(mu)/dq, or the geometric Jacobian in the base frame [v; omega]."""
        out = _empty(self._jac_shape)
        try:
            if not (type(q) is _ndarray and q.dtype is _F64 and q.strides == _VECTOR_STRIDES and q.shape == self._q_shape
                    and self._jacobian_if_finite(q, out)):
                q = joint_values(self, q)
                self._jacobian(q, out)
        except ZeroDivisionError:  # numba's Python error model raises on 1/0 (e.g. 1/q at q = 0)
            raise _not_finite(self, q, "Jacobian") from None
        if self._vector_task and not self._finite(out.ravel()):
            raise _not_finite(self, q, "Jacobian")
        return out

    def jacobian_into(self, q, out) -> np.ndarray:
        """jacobian(q) written into ``out`` (a writeable C-contiguous float64 (m, n) array), which is
        returned: nothing is allocated (see :meth:`fk_into`)."""
        if not (type(out) is _ndarray and out.dtype is _F64 and out.shape == self._jac_shape and out.flags.carray):
            check_out(out, self._jac_shape, "out")
        if out is q or _may_overlap(q, out):
            check_apart(q, out)
        try:
            if not (type(q) is _ndarray and q.dtype is _F64 and q.strides == _VECTOR_STRIDES and q.shape == self._q_shape
                    and self._jacobian_if_finite(q, out)):
                q = joint_values(self, q)
                self._jacobian(q, out)
        except ZeroDivisionError:  # numba's Python error model raises on 1/0 (e.g. 1/q at q = 0)
            raise _not_finite(self, q, "Jacobian") from None
        if self._vector_task and not self._finite(out.ravel()):
            raise _not_finite(self, q, "Jacobian")
        return out

    def points(self, q) -> np.ndarray:
        """(k, d) positions of the drawable points (joint origins, tool) at q."""
        out = np.empty(self.module.POINTS_SHAPE)
        q = joint_values(self, q)
        try:
            self._points(q, out)
        except ZeroDivisionError:
            raise _not_finite(self, q, "points") from None
        if self._vector_task and not self._finite(out.ravel()):
            raise _not_finite(self, q, "points")
        return out
