"""numba extensions the jitted runtime needs and numba lacks: a monotonic clock, a cheap 2-D view, and
arrays at a memory address (so that a Python caller passes its own work arrays as ints).

All are written in llvmlite (or numba.carray) so that the cached entry points of the generated modules stay
static calls: no object-mode escape and no call into numba's C helpers.
"""
from __future__ import annotations

import ctypes

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.core.imputils import impl_ret_borrowed
from numba.extending import intrinsic, overload
from numba.np.arrayobj import make_array, populate_array


@intrinsic
def _monotonic_ns(typingctx):
    """clock_gettime(CLOCK_MONOTONIC) in ns, from nopython code. (numba.objmode would do, but it
    ties the cached code to the importing module's name, which differs between
    ``from generated import x`` and ``ikgen.load``.) Linux: CLOCK_MONOTONIC is 1."""
    def codegen(context, builder, signature, args):
        i64 = ir.IntType(64)
        timespec = ir.LiteralStructType([i64, i64])
        ts = cgutils.alloca_once(builder, timespec)
        fnty = ir.FunctionType(ir.IntType(32), [ir.IntType(32), timespec.as_pointer()])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        builder.call(fn, [ir.Constant(ir.IntType(32), 1), ts])
        sec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 0))
        nsec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 1))
        return builder.add(builder.mul(sec, ir.Constant(i64, 1_000_000_000)), nsec)
    return types.int64(), codegen


@numba.njit(inline="always")
def monotonic_seconds():
    """Monotonic wall time in seconds."""
    return _monotonic_ns() * 1e-9


def view2d(arr, start, rows, cols):
    """The (rows, cols) C-contiguous view of arr[start:start + rows * cols] for a 1-D C-contiguous
    arr, sharing its memory. In Python (NUMBA_DISABLE_JIT=1) this is the slice and reshape; in
    compiled code it is pointer arithmetic (_view2d_ptr), because numba's reshape calls a helper
    in C. No bounds check: callers size their buffers first (the entry points check ws,
    layout.scratch_size sizes scratch)."""
    return arr[start:start + rows * cols].reshape((rows, cols))


@intrinsic
def _view2d_ptr(typingctx, arr, start, rows, cols):
    """view2d for compiled code (see view2d)."""
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C"):
        return None
    view = types.Array(arr.dtype, 2, "C")

    def codegen(context, builder, signature, args):
        source = make_array(signature.args[0])(context, builder, args[0])
        out = make_array(view)(context, builder)
        first, nrows, ncols = (context.cast(builder, v, t, types.intp) for v, t in zip(args[1:], signature.args[1:]))
        itemsize = context.get_constant(types.intp, context.get_abi_sizeof(context.get_data_type(view.dtype)))
        populate_array(out, data=builder.gep(source.data, [first]), shape=cgutils.pack_array(builder, [nrows, ncols]),
                       strides=cgutils.pack_array(builder, [builder.mul(ncols, itemsize), itemsize]),
                       itemsize=itemsize, meminfo=source.meminfo, parent=source.parent)
        return impl_ret_borrowed(context, builder, view, out._getvalue())

    return view(arr, start, rows, cols), codegen


@overload(view2d, inline="always")
def _view2d_compiled(arr, start, rows, cols):
    if isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C":
        return lambda arr, start, rows, cols: _view2d_ptr(arr, start, rows, cols)
    return None


def floats_at(address, shape):
    """The C-contiguous float64 array of ``shape`` (an int or a tuple) at memory ``address`` (an
    int: the data address of an array the caller keeps alive), sharing that memory. An int costs
    the Python -> compiled call a few ns where an array argument costs ~100 ns (numba wraps each in
    a reference-counted record and takes the GIL to release it). No check of any kind: callers
    pass addresses of arrays of at least that size. In Python (NUMBA_DISABLE_JIT=1) a ctypes view."""
    return _view_at(address, shape, ctypes.c_double)


def ints_at(address, shape):
    """floats_at for int64 arrays."""
    return _view_at(address, shape, ctypes.c_int64)


def bools_at(address, shape):
    """floats_at for numpy bool arrays (one byte per entry)."""
    return _view_at(address, shape, ctypes.c_bool)


def _view_at(address, shape, ctype):
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    count = 1
    for size in shape:
        count *= size
    return np.ctypeslib.as_array((ctype * max(count, 1)).from_address(address))[:count].reshape(shape)


def _pointer_intrinsic(dtype):
    @intrinsic
    def pointer(typingctx, address):
        if not isinstance(address, types.Integer):
            return None
        pointer_type = types.CPointer(dtype)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(pointer_type))
        return pointer_type(address), codegen
    return pointer


_float_pointer = _pointer_intrinsic(types.float64)
_int_pointer = _pointer_intrinsic(types.int64)
_bool_pointer = _pointer_intrinsic(types.boolean)


@overload(floats_at, inline="always")
def _floats_at_compiled(address, shape):
    if isinstance(address, types.Integer):
        return lambda address, shape: numba.carray(_float_pointer(address), shape)
    return None


@overload(ints_at, inline="always")
def _ints_at_compiled(address, shape):
    if isinstance(address, types.Integer):
        return lambda address, shape: numba.carray(_int_pointer(address), shape)
    return None


@overload(bools_at, inline="always")
def _bools_at_compiled(address, shape):
    if isinstance(address, types.Integer):
        return lambda address, shape: numba.carray(_bool_pointer(address), shape)
    return None
