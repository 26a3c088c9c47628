"""RobotSpec + KinematicModel -> the text of a generated module (pure: no I/O).

The header above the module's text is made by ikgen.generated_format, which also reads it back
(without sympy) for ``ikgen check`` and for load-time staleness checks.
"""
from __future__ import annotations

import string

from ikgen.analysis.closed_form import clean_floats, closed_form, jacobian_wrist
from ikgen.analysis.families import family_doc, family_method
from ikgen.analysis.free_joint import free_joint_doc, free_joint_geometry, free_joint_table, plain_start_joint
from ikgen.analysis.start_table import start_table
from ikgen.codegen.kernel_source import jitted_source
from ikgen.codegen.kernels import plan_kernels, with_joint_trig
from ikgen.generated_format import FORMAT_VERSION, make_file
from ikgen.runtime import RUNTIME_SHA256
from ikgen.runtime.angles import TWO_PI
from ikgen.runtime.layout import FREE_BUFFER, scratch_size
from ikgen.symbolic.model import turn_periodic

_MODULE = string.Template('''"""$docstring"""
import math
import sys

import numba
import numpy as np

from ikgen import runtime as _runtime
from ikgen.runtime import all_solutions_core as _all_solutions
from ikgen.runtime import family_solvers as _families$free_import
from ikgen.runtime import codes as _codes
from ikgen.runtime import lie as _lie
from ikgen.runtime import loop as _loop
from ikgen.runtime import robot as _robot
from ikgen.runtime._numba_ext import bools_at as _bools_at
from ikgen.runtime._numba_ext import floats_at as _floats_at
from ikgen.runtime._numba_ext import ints_at as _ints_at
from ikgen.runtime._numba_ext import view2d as _view2d

FORMAT_VERSION = $format_version
NAME = $name
SOURCE = $source
SOURCE_SHA256 = "$source_sha"
RUNTIME_SHA256 = "$runtime_sha"
DESCRIPTION = $description
DOF = $dof
JOINT_NAMES = $joint_names
JOINT_TYPES = $joint_types
Q_LOWER = np.array($lower)
Q_UPPER = np.array($upper)
CONTINUOUS = np.array($continuous)
# joints whose FK repeats every turn and whose limits span one: past a limit, the loop moves them a
# turn back inside instead of clamping (joint_space.project)
WRAPS = np.array($wraps)
# some joint turns less than a full circle: the loop holds joints at their limits (steps.damped_solve)
HOLD_AT_LIMITS = $hold
TASK = $task
TASK_NAMES = $task_names
TASK_DIM = $task_dim
POINT_NAMES = $point_names
POINTS_SHAPE = $points_shape
OPS = $ops  # operation counts after CSE, per kernel

_runtime.check_module(__file__, RUNTIME_SHA256, SOURCE)


$kernels

# Start table (analysis/start_table.py): $table_rows configurations drawn uniformly within the limits and
# their FK ($table_f_doc), rounded. A DLS solve starts from the row whose pose
# is nearest its target when that is nearer than q0's, and restarts from the next nearest (loop.solve).
START_Q = $table_q
START_F = $table_f
START_ROT_WEIGHT = $rot_weight  # $rot_weight_doc
START_NEAR = $near  # a q0 nearer its target than this (1e-4 reach^2) is kept without ranking
_START_F_BY_COLUMN = np.ascontiguousarray(START_F.T)  # (columns, rows): the ranking vectorises over rows

# Closed form (analysis/closed_form.py, analysis/families.py): $closed_form_doc
CLOSED_FORM = $closed_form
CLOSED_FORM_METHOD = $closed_form_method
# the joints in the order the family solves them (reversed: solved on the chain read from the tool)
CLOSED_FORM_JOINTS = $closed_form_joints
CLOSED_FORM_GEOMETRY = np.array($closed_form_geometry)  # family_geometry.pack_geometry's layout
closed_form_seed = $closed_form_start  # the answer nearest q0 within the limits (the DLS start)
closed_form_all = $closed_form_all  # every raw answer (runtime/family_solvers.py)$free_constants
# axes that meet in one point, for ik_all's singularity test (all_solutions_core.wrist_det): first
# joint, count (0: none), 1.0 when the point is fixed in the tool frame (else the base's), the point
JACOBIAN_WRIST = np.array($jacobian_wrist)


# float64 entries of solve_into's ws: info (8), the task value F, the Jacobian J, the loop's scratch
WORKSPACE_SIZE = $ws_size
_F_AT = 8
_J_AT = 8 + $value_size
_SCRATCH_AT = 8 + $value_size + $task_dim * $dof


@numba.njit(inline="always")
def _shapes_ok(target, q0, params, iparams, q_out, ws, hist):
    """The sizes the loop indexes without bounds checks (a wrong size would read past an array)."""
    return ($target_shape_check and q0.shape[0] == $dof and q_out.shape[0] == $dof
            and params.shape[0] >= 4 + $task_dim and iparams.shape[0] >= 7 and ws.shape[0] >= WORKSPACE_SIZE
            and (hist.shape[0] == 0 or hist.shape[1] == $dof + 1))


# hold as a run-time bool, not a literal: every caller of _solve_core then shares one compiled copy
_HOLD, _HOLD_ALWAYS = np.bool_(HOLD_AT_LIMITS), np.bool_(True)


# The shared loop (ikgen.runtime.loop.solve) with this robot's kernels and constants, jitted once and
# cached with this module: _solve_core(lower, upper, continuous, hold, target, q0, params, iparams,
# F, J, scratch, q_out, info, hist). solve_into, solve_batch_into and all_locked_into call it.
_solve_core = _loop.bind(globals(), fk_jacobian, $residual, $rank, $loop_start, $dof, $task_dim, WRAPS,
                         START_Q, _START_F_BY_COLUMN, START_ROT_WEIGHT, START_NEAR, $loop_geometry)


# reassoc/contract let LLVM vectorise the loop's small dot products; no "no-NaN" assumptions,
# so the loop's finiteness checks stay valid.
@numba.njit(cache=True, fastmath={"reassoc", "contract"})
def solve_into(target, q0, params, iparams, q_out, ws, hist):
    """One IK solve, all iterations and restarts in this call, nothing allocated (see
    ikgen.runtime.loop for params, iparams and hist). target: $target_doc; q0, q_out: ($dof,);
    ws: float64[WORKSPACE_SIZE], reusable; ws[:8] receives the info vector."""
    if not _shapes_ok(target, q0, params, iparams, q_out, ws, hist):
        raise ValueError("solve_into: an array has the wrong size for this robot (see the docstring)")
    info = ws[0:8]
    if not $target_ok(target):
        info[:] = 0.0
        info[0] = _codes.INVALID
        return
    _solve_core(Q_LOWER, Q_UPPER, CONTINUOUS, _HOLD, target, q0, params, iparams, $value_view,
                _view2d(ws, _J_AT, $task_dim, $dof), ws[_SCRATCH_AT:], q_out, info, hist)


# The entry points the Python facade calls (ikgen.runtime.bound, kinematics): the same kernels with
# the facade's checks done in the same compiled call. An array argument costs a call from Python
# ~100 ns to unbox (numba wraps it in a reference-counted record and takes the GIL to release it),
# an int a few ns, so solve_at takes the caller's own work arrays by address.
@numba.njit(cache=True, fastmath={"reassoc", "contract"})
def solve_at(target, q0, q_out, params_at, params_size, iparams_at, iparams_size, ws_at):
    """solve_into(target, q0, params, iparams, q_out, ws, hist with no rows), with params
    (float64[params_size], at least 4 + $task_dim), iparams (int64[iparams_size], at least 7) and
    ws (float64[WORKSPACE_SIZE]) given by the data addresses of C-contiguous arrays of those sizes
    that the caller keeps alive (unchecked: another address or size crashes the process);
    returns the status code (ws[0])."""
    ws = _floats_at(ws_at, WORKSPACE_SIZE)
    solve_into(target, q0, _floats_at(params_at, params_size), _ints_at(iparams_at, iparams_size), q_out, ws,
               _floats_at(ws_at, (0, $dof + 1)))
    return int(ws[0])


@numba.njit(cache=True)
def fk_if_finite(q, out):
    """fk(q, out) and True when every entry of q is finite; else False, out untouched."""
    if not _lie.all_finite(q):
        return False
    fk(q, out)
    return True


@numba.njit(cache=True)
def jacobian_if_finite(q, J_out):
    """jacobian(q, J_out) and True when every entry of q is finite; else False, J_out untouched."""
    if not _lie.all_finite(q):
        return False
    jacobian(q, J_out)
    return True


@numba.njit(cache=True, parallel=True, fastmath={"reassoc", "contract"})
def solve_batch_into(targets, q0s, params, iparams, q_out, info_out):
    """Many solves across the machine's cores (numba prange). targets: (N, $target_shape_doc);
    q0s, q_out: (N, $dof); info_out: (N, 8). Problem i seeds its restarts with iparams[3] + i,
    so the answers do not depend on the number of threads. The problems run in blocks, each
    with one work space (one allocation per block, not per problem)."""
    count = q0s.shape[0]
    blocks = min(count, 256)
    hist = np.empty((0, $dof + 1))
    for c in numba.prange(blocks):
        ws = np.empty(WORKSPACE_SIZE)
        ip = iparams.copy()
        F = $value_view
        J = _view2d(ws, _J_AT, $task_dim, $dof)
        scratch = ws[_SCRATCH_AT:]
        for i in range(c * count // blocks, (c + 1) * count // blocks):
            if not $target_ok(targets[i]):
                info_out[i, :] = 0.0
                info_out[i, 0] = _codes.INVALID
                continue
            ip[3] = iparams[3] + i
            _solve_core(Q_LOWER, Q_UPPER, CONTINUOUS, _HOLD, targets[i], q0s[i], params, ip, F, J, scratch,
                        q_out[i], info_out[i], hist)


# revolute joints: compared modulo a turn when ik_all de-duplicates its answers
REVOLUTE = np.array($revolute)


@numba.njit(inline="always")
def _solve_own_limits(target, q0, params, iparams, q_out, ws, hist, lower, upper, continuous):
    """solve_into (the robot's limits; lower, upper, continuous are those)."""
    solve_into(target, q0, params, iparams, q_out, ws, hist)


@numba.njit(inline="always")
def _solve_within(target, q0, params, iparams, q_out, ws, hist, lower, upper, continuous):
    """The loop within other limits (a locked joint: lower = upper), held at them (a closed-form
    start is taken only when one lies within them)."""
    _solve_core(lower, upper, continuous, _HOLD_ALWAYS, target, q0, params, iparams, $value_view,
                _view2d(ws, _J_AT, $task_dim, $dof), ws[_SCRATCH_AT:], q_out, ws[0:8], hist)


@numba.njit(inline="always")
def _confirm(target, q, trig, params, iparams, ws):
    """ik_all's check of a closed-form answer q within the limits: one evaluation and residual, as
    the loop's first; returns the error, and when it meets tol ws[0:8] and J are as the loop leaves
    them then. trig: the raw answer's row (angles, then the cosines and sines its family wrote, NaN
    in trig[$dof] where it wrote none)."""
    J = _view2d(ws, _J_AT, $task_dim, $dof)
    F = $value_view
$confirm_evaluation
    err, pos, rot = $residual(F, target, iparams[4], J, ws[_SCRATCH_AT:_SCRATCH_AT + $task_dim],
                              params[4:4 + $task_dim], _view2d(ws, _SCRATCH_AT + $task_dim, 3, 3))
    return _all_solutions.confirmed(ws, params[0], err, pos, rot)


@numba.njit(inline="always")
def _all_shapes_ok(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams, metric_w, ws,
                   hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary):
    return (_shapes_ok(target, q0, params, ip_each, q0, ws, hist) and ip_full.shape[0] >= 7
            and params_full.shape[0] == params.shape[0] and aparams.shape[0] >= 8 and metric_w.shape[0] == $dof
            and lower.shape[0] == $dof and upper.shape[0] == $dof and continuous.shape[0] == $dof
            and raw_q.shape[1] == 3 * $dof and raw_exact.shape[0] >= raw_q.shape[0] and base.shape[1] == $dof
            and base_meta.shape[0] >= base.shape[0] and base_meta.shape[1] == 8 and q_out.shape[1] == $dof
            and meta.shape[0] >= q_out.shape[0] and meta.shape[1] == 8
            and summary.shape[0] >= 8 + 2 * $dof + max($dof * $dof, 3 * $dof, 8))


@numba.njit(cache=True)
def all_into(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams, metric_w, ws, hist,
             raw_q, raw_exact, base, base_meta, q_out, meta, summary):
    """Every answer of one target in this call (ikgen.runtime.all_solutions_core has the packed
    arguments): the closed form's answers or sampled starts, each polished and confirmed by
    solve_into, de-duplicated, expanded over turns and sorted; returns their number (-1: the
    target is not a proper pose). lower, upper, continuous: (DOF,) the robot's limits."""
    if not _all_shapes_ok(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams,
                          metric_w, ws, hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary):
        raise ValueError("all_into: an array has the wrong size for this robot (see the docstring)")
    if not $target_ok(target):
        summary[:8] = -1.0
        return -1
    return _all_solutions.all_solutions(
        _solve_own_limits, _confirm, $closed_form_all, ($dof, $task_dim, lower, upper, continuous, REVOLUTE,
                                                          CLOSED_FORM_GEOMETRY, JACOBIAN_WRIST),
        target, q0, params, params_full, ip_each, ip_full, aparams, metric_w, _view2d(ws, _J_AT, $task_dim, $dof),
        $value_matrix, ws, hist, (raw_q, raw_exact, base, base_meta, q_out, meta, summary))


@numba.njit(cache=True)
def all_locked_into(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams, metric_w, ws,
                    hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary):
    """all_into by sampled starts within other limits (a locked joint: lower = upper)."""
    if not _all_shapes_ok(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams,
                          metric_w, ws, hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary):
        raise ValueError("all_locked_into: an array has the wrong size for this robot (see the docstring)")
    if not $target_ok(target):
        summary[:8] = -1.0
        return -1
    return _all_solutions.all_solutions(
        _solve_within, _confirm, _families.no_all, ($dof, $task_dim, lower, upper, continuous, REVOLUTE,
                                                        CLOSED_FORM_GEOMETRY, JACOBIAN_WRIST),
        target, q0, params, params_full, ip_each, ip_full, aparams, metric_w, _view2d(ws, _J_AT, $task_dim, $dof),
        $value_matrix, ws, hist, (raw_q, raw_exact, base, base_meta, q_out, meta, summary))
$free_entry

# all_into with its arrays passed by address (ikgen.runtime.all_solutions_core has the layout): the
# call ik_all and robot.all_solver make, ints where all_into takes 20 arrays
@numba.njit(cache=True)
def all_at(target, q0, dest, settings_at, iparams_at, continuous_at, buffers_at, base_rows, rows):
    """all_into(target, q0, ...) with lower, upper, params, params_full, aparams, metric_w read from
    the settings at settings_at, ip_each and ip_full from the int64 iparams at iparams_at, continuous
    from the bool array at continuous_at and the buffers (base_rows and rows rows) from buffers_at:
    data addresses of C-contiguous arrays of at least those sizes that the caller keeps alive
    (unchecked: another address crashes the process). dest (k, DOF): the first answers are copied
    there too (k = 0: none; all_solver.into's array, so that Python copies nothing), and packed
    after the summary for the result (_all_solutions.finish_at). Returns all_into's count with the
    summary's flags above it (layout.ALL_COUNT_BITS ...), or -2 when q0 is not finite or not within
    the limits (nothing written)."""
    lower, upper, params, params_full, aparams, metric_w = _all_solutions.settings_at(settings_at, $dof, $task_dim)
    continuous = _bools_at(continuous_at, $dof)
    if q0.shape[0] != $dof or not _all_solutions.q0_within(q0, $dof, lower, upper, continuous):
        return -2
    ws, raw_q, raw_exact, base, base_meta, q_out, meta, summary = _all_solutions.buffers_at(
        buffers_at, WORKSPACE_SIZE, $dof, base_rows, rows)
    count = all_into(target, q0, lower, upper, continuous, params, params_full,
                     _ints_at(iparams_at, _all_solutions.AT_IPARAMS),
                     _ints_at(iparams_at + 8 * _all_solutions.AT_IPARAMS, _all_solutions.AT_IPARAMS), aparams,
                     metric_w, ws, _floats_at(buffers_at, (0, $dof + 1)), raw_q, raw_exact, base, base_meta, q_out,
                     meta, summary)
    return _all_solutions.finish_at(dest, q_out, meta, summary, count, target, _all_solutions.packed_at(
        buffers_at, WORKSPACE_SIZE, $dof, base_rows, rows))


#: The Python API for this robot: robot.fk(q), robot.jacobian(q), robot.ik(target, ...).
robot = _robot.Robot(sys.modules[__name__])
ik = robot.ik
''')


def _floats(values):
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def _table(rows, width) -> str:
    if not rows:
        return f"np.zeros((0, {width}))"
    return "np.array([\n" + ",\n".join("    " + _floats(row) for row in rows) + ",\n])"


_FREE_CONSTANTS = string.Template("""

# Free-joint closed form (analysis/free_joint.py, runtime/free_joint.py): with one of these joints
# locked at a value v, the other six form a chain of the exact family named (its geometry packed at v
# on each call); ik(locked={name: v}) starts from its answer nearest q0, ik_all(free={name: v})
# returns its complete set. (joint, family, method):
$rows
FREE_JOINT_GEOMETRY = np.array($geometry)  # runtime/free_joint.py's layout""")

_FREE_ENTRY = string.Template("""

@numba.njit(cache=True)
def all_free_into(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams, metric_w, ws,
                  hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary, free):
    \"\"\"all_locked_into from the free-joint closed form's answers (runtime/free_joint.py: free_all; free:
    float64[layout.FREE_BUFFER], free[0] the locked joint, free[1] its value, free[2] out: 1.0 when its
    family holds there).\"\"\"
    if not (_all_shapes_ok(target, q0, lower, upper, continuous, params, params_full, ip_each, ip_full, aparams,
                           metric_w, ws, hist, raw_q, raw_exact, base, base_meta, q_out, meta, summary)
            and free.shape[0] >= $free_buffer):
        raise ValueError("all_free_into: an array has the wrong size for this robot (see the docstring)")
    if not _lie.pose_target_ok(target):
        summary[:8] = -1.0
        return -1
    return _all_solutions.all_solutions(
        _solve_within, _confirm, _free_joint.free_all, ($dof, $task_dim, lower, upper, continuous, REVOLUTE,
                                                         (FREE_JOINT_GEOMETRY, free), JACOBIAN_WRIST),
        target, q0, params, params_full, ip_each, ip_full, aparams, metric_w, _view2d(ws, _J_AT, $task_dim, $dof),
        $value_matrix, ws, hist, (raw_q, raw_exact, base, base_meta, q_out, meta, summary))


@numba.njit(cache=True)
def all_free_at(target, q0, dest, free, settings_at, iparams_at, continuous_at, buffers_at, base_rows, rows):
    \"\"\"all_free_into with the settings and buffers by address, as all_at reads them (the same
    contract); free as all_free_into's, with free[0] = k a joint of FREE_JOINTS and free[1] = v
    within its limits (the caller checks both). Joint k is held at v (its limits v, v; q0's value
    replaced by v) and the free-joint closed form gives the candidates. Returns as all_at does
    (the count and flags; -2 when q0 is not finite or not within the limits, nothing written).\"\"\"
    lower0, upper0, params, params_full, aparams0, metric_w = _all_solutions.settings_at(settings_at, $dof, $task_dim)
    continuous0 = _bools_at(continuous_at, $dof)
    if q0.shape[0] != $dof or not _all_solutions.q0_within(q0, $dof, lower0, upper0, continuous0):
        return -2
    k = int(free[0])
    v = free[1]
    lower, upper, continuous = lower0.copy(), upper0.copy(), continuous0.copy()
    start, aparams = q0.copy(), aparams0.copy()
    lower[k] = v
    upper[k] = v
    continuous[k] = False
    start[k] = v
    aparams[5] = 1.0  # the locked chain's closed form (the arm itself has none)
    ws, raw_q, raw_exact, base, base_meta, q_out, meta, summary = _all_solutions.buffers_at(
        buffers_at, WORKSPACE_SIZE, $dof, base_rows, rows)
    count = all_free_into(target, start, lower, upper, continuous, params, params_full,
                          _ints_at(iparams_at, _all_solutions.AT_IPARAMS),
                          _ints_at(iparams_at + 8 * _all_solutions.AT_IPARAMS, _all_solutions.AT_IPARAMS), aparams,
                          metric_w, ws, _floats_at(buffers_at, (0, $dof + 1)), raw_q, raw_exact, base, base_meta,
                          q_out, meta, summary, free)
    return _all_solutions.finish_at(dest, q_out, meta, summary, count, target, _all_solutions.packed_at(
        buffers_at, WORKSPACE_SIZE, $dof, base_rows, rows))
""")


def _free_joint_parts(spec, kernels):
    """The template's free-joint parts: empty for an arm without a lockable joint (its bytes are
    then those of an arm the free-joint closed form does not know)."""
    from ikgen.analysis.closed_form import chain_at_zero

    chain = chain_at_zero(spec, kernels) if spec.task == "pose" and spec.dof == 7 else None
    table = free_joint_table(spec, chain)
    if not table:
        return {"free_import": "", "free_constants": "", "free_entry": "", "loop_start": None,
                "loop_geometry": "CLOSED_FORM_GEOMETRY"}, []
    geometry = clean_floats(free_joint_geometry(spec, chain, table, plain_start_joint(table, spec.dof)))
    rows = "FREE_JOINTS = (\n" + "".join(f"    {row!r},\n" for row in free_joint_doc(table)) + ")"
    return {"free_import": "\nfrom ikgen.runtime import free_joint as _free_joint",
            "free_constants": _FREE_CONSTANTS.substitute(rows=rows, geometry=_floats(geometry)),
            "free_entry": _FREE_ENTRY.substitute(dof=spec.dof, task_dim=spec.task_dim, free_buffer=FREE_BUFFER,
                                            value_matrix="_view2d(ws, _F_AT, 4, 4)"),
            "loop_start": "_free_joint.free_joint_seed", "loop_geometry": "FREE_JOINT_GEOMETRY"}, table


_TURN = TWO_PI - 1e-9  # limits at least this far apart let a joint turn a full circle


def render_module(spec, model, source_label: str) -> str:
    """The complete text of generated/<name>.py. ``source_label``: the robot file's path as the
    header shows it (relative, so output does not depend on where it was built)."""
    kernels, points_shape = plan_kernels(model)
    # the label lands in comment lines: a newline in a file name must not start a line of code
    source_label = "".join(c if c.isprintable() else f"\\x{ord(c):02x}" for c in source_label)
    joints = spec.joints
    task_doc = {
        "vector": f"task = ({', '.join(spec.task_names)})",
        "pose": "task = the full pose T_base_tool of the tool frame (4x4)",
        "position": "task = the position (x, y, z) of the tool origin in the base frame",
    }[spec.task]
    kinds = ", ".join(f"{sum(j.type == t for j in joints)} {t}" for t in ("revolute", "prismatic")
                      if any(j.type == t for j in joints))
    value_size = 16 if spec.task == "pose" else spec.task_dim  # F: a 4x4 pose or the m task values
    docstring = f"Kinematic kernels for {spec.name!r}: {kinds} joint(s); {task_doc}."
    fk_kernel = next(k for k in kernels if k.name == "fk")
    table_q, table_f, rot_weight, near = start_table(spec, fk_kernel)
    form, geometry = closed_form(spec, kernels)
    free, free_table = _free_joint_parts(spec, kernels)
    # ik_all confirms a closed form's raw answers (the arm's, or a free joint's) by an FK from their
    # own cosines and sines (those are most of the kernel's time); other arms have no such answers
    trig_kernels = [with_joint_trig(next(k for k in kernels if k.name == "fk_jacobian"),
                                    [j.type for j in spec.joints])] if form or free_table else []
    if free_table:
        docstring += " Free-joint closed form: " + "; ".join(
            f"{name} locked -> {kind}" for _, name, kind in free_table) + "."
    closed_form_start = f"_families.{form}_seed" if form else "_families.no_seed"
    if free["loop_start"] is None:
        free["loop_start"] = closed_form_start
    body = _MODULE.substitute(
        **free,
        docstring=docstring,
        format_version=FORMAT_VERSION,
        name=repr(spec.name),
        source=repr(source_label),
        source_sha=spec.sha256(),
        runtime_sha=RUNTIME_SHA256,
        description=repr(spec.description),
        dof=spec.dof,
        joint_names=repr(tuple(j.name for j in joints)),
        joint_types=repr(tuple(j.type for j in joints)),
        lower=_floats(j.lower for j in joints),
        upper=_floats(j.upper for j in joints),
        continuous=repr([bool(j.continuous) for j in joints]),
        wraps=repr([bool(periodic and not j.continuous and j.upper - j.lower >= _TURN)
                    for j, periodic in zip(joints, turn_periodic(model))]),
        hold=repr(any(not j.continuous and j.upper - j.lower < _TURN for j in joints)),
        task=repr(spec.task),
        task_names=repr(tuple(spec.task_names)),
        task_dim=spec.task_dim,
        point_names=repr(tuple(name for name, _ in spec.points)) if spec.form == "fk" else repr(()),
        points_shape=repr(points_shape),
        ops=repr({k.name: k.ops for k in kernels}),
        kernels="\n\n".join(jitted_source(k) for k in kernels + trig_kernels),
        confirm_evaluation=(f"    if trig[{spec.dof}] == trig[{spec.dof}]:  # the root's own cosines and sines "
                            "(closed_form_pick.store_angles)\n        fk_jacobian_trig(q, trig, F, J)\n"
                            "    else:\n        fk_jacobian(q, F, J)" if trig_kernels else "    fk_jacobian(q, F, J)"),
        target_doc="(4, 4) T_base_tool" if spec.task == "pose" else f"({spec.task_dim},)",
        value_view="_view2d(ws, _F_AT, 4, 4)" if spec.task == "pose" else "ws[_F_AT:_J_AT]",
        value_size=value_size,
        ws_size=8 + value_size + spec.task_dim * spec.dof + scratch_size(spec.dof, spec.task_dim),
        target_shape_check=("target.shape[0] == 4 and target.shape[1] == 4" if spec.task == "pose"
                            else f"target.shape[0] == {spec.task_dim}"),
        target_shape_doc="4, 4" if spec.task == "pose" else f"{spec.task_dim}",
        residual="_lie.pose_residual" if spec.task == "pose" else "_lie.vector_residual",
        rank="_lie.pose_start_rank" if spec.task == "pose" else "_lie.vector_start_rank",
        table_rows=len(table_q),
        table_f_doc="rotation row-major, then position" if spec.task == "pose" else "the task values",
        table_q=_table(table_q, spec.dof),
        table_f=_table(table_f, 12 if spec.task == "pose" else spec.task_dim),
        rot_weight=repr(rot_weight),
        rot_weight_doc=("m^2 per unit |dR|_F^2 in the ranking (lie.pose_start_rank)" if spec.task == "pose"
                        else "unused: a vector task has no rotation"),
        near=repr(near),
        closed_form=repr(form),
        closed_form_doc=family_doc(form),
        closed_form_method=repr(family_method(form)),
        closed_form_joints=repr(tuple(range(5, -1, -1)) if form and form.endswith("_mirrored")
                                else tuple(range(spec.dof)) if form else ()),
        closed_form_geometry=_floats(geometry),
        jacobian_wrist=_floats(jacobian_wrist(spec, kernels)),
        value_matrix="_view2d(ws, _F_AT, 4, 4)" if spec.task == "pose" else f"_view2d(ws, _J_AT, {spec.task_dim}, {spec.dof})",
        closed_form_start=closed_form_start,
        closed_form_all=f"_families.{form}_all" if form else "_families.no_all",
        target_ok="_lie.pose_target_ok" if spec.task == "pose" else "_lie.all_finite",
        revolute=repr([j.type == "revolute" for j in joints]),
    )
    return make_file(body, source_label, spec.sha256(), RUNTIME_SHA256, origin=spec.origin)
