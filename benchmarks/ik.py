"""IK speed and success against peer libraries, by the protocol of benchmarks/PROTOCOL.md.

Run from the repository root (peers come from the `bench` extra: pip install -e '.[bench]'):

    IKGEN_CACHE_DIR=/tmp/ikgen-cache PYTHONPATH=. python benchmarks/ik.py [--n 500] [--robots ur5_urdf panda_urdf]
        [--seed 0] [--skip-peers] [--skip-baselines] [--baseline-n 100] [--out benchmarks/results]

(~15 minutes with the defaults on a 2-core machine once ikgen's cache is warm; the first run
also generates and compiles every robot.)

Per robot: N problems, target = FK of a configuration drawn uniformly within the joint limits,
start = a second independent draw; every solver gets the same targets and starts (numpy,
fixed seed). Every row is timed in two protocols on the same problems: tight (calls back to
back) and interleaved (each timed call preceded by a fixed piece of unrelated work, outside the
timed interval: see _interleave.Interleave); the table gives both and their ratio. Success is
judged by one independent check: ikgen's generated FK of the answer
(robot.fk(q)) against the target - position error (m) and rotation angle |log(R_t^T R)| (rad,
ikgen.runtime.lie.rotation_error) - at the protocol's tolerance (1e-5 m / 1e-4 rad) and at
ikgen's own bar (1e-9 / 1e-9), and the answer within the joint limits. Each single call is
timed with time.perf_counter after warm-up, failures included. Timings are never asserted.

Solvers: ikgen (robot.ik facade; the raw generated entry point module.solve_into with
preallocated arrays, through numba's dispatcher and as its compiled entry point, and the
compiled entry point of `module.solve_at` that the facade calls (the same solve, the work arrays
passed by address); on the peers' robots the facade over the compiled twin of `ikgen compile`,
unless --no-compiled; robot.ik_batch throughput), each peer that imports (roboticstoolbox ik_LM
tight and single-start, pytracik, ikpy, a pinocchio damped-least-squares loop; on the MJCF robots
ur5e_mjcf and panda_mjcf only pinocchio, which reads the same MJCF file), and two
naive baselines written here: sympy.lambdify FK + Jacobian with a numpy LM loop, and a central
finite-difference Jacobian of the generated FK with the same numpy loop.

Writes benchmarks/results/ik.md and ik.json (or --out DIR).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
import traceback
import warnings
import xml.etree.ElementTree as ET

import _common  # noqa: F401  (before numpy: pins BLAS threads to 1)
import numpy as np

import ikgen
from ikgen.progress import Progress
from ikgen.runtime.lie import rotation_error, rotation_log_np
from _interleave import BLOCK, Interleave, clock_overhead, time_both

ROOT = _common.ROOT
TOLS = {"1e-5": (1e-5, 1e-4), "1e-9": (1e-9, 1e-9)}
WARMUP = 5

# robots whose peers we run: URDF path (for peers), base link, tip link
PEER_ROBOTS = {
    "ur5_urdf": ("robots/urdf/ur5_robot.urdf", "base_link", "tool0"),
    "panda_urdf": ("robots/urdf/panda.urdf", "panda_link0", "panda_link8"),
    "planar2r": (None, "base", "tip"),  # URDF written at run time (unit links about z)
}
# MJCF robots and the file, base body and tip body/site the peers read: of the peers only
# pinocchio reads MJCF (pin.buildModelFromMJCF), the others are reported as skipped
MJCF_PEER_ROBOTS = {
    "ur5e_mjcf": ("robots/mjcf/universal_robots_ur5e/ur5e.xml", "base", "wrist_3_link"),
    "panda_mjcf": ("robots/mjcf/franka_emika_panda/panda_nohand.xml", "link0", "attachment_site"),
}

PLANAR2R_URDF = """<?xml version="1.0"?>
<robot name="planar2r">
  <link name="base"/>
  <joint name="theta1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1" velocity="1"/>
  </joint>
  <link name="link1"/>
  <joint name="theta2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1" velocity="1"/>
  </joint>
  <link name="link2"/>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
"""


class Unavailable(Exception):
    """A solver that cannot run here (not installed, not applicable); the message says why."""


def urdf_only(ctx, who):
    """Unavailable on an MJCF robot: the peer reads URDF only."""
    if ctx.get("mjcf"):
        raise Unavailable(f"{who} reads URDF, not MJCF")


# -- problems and the independent check --------------------------------------------------------------
def problems(robot, n, seed):
    rng = np.random.default_rng(seed)
    q_target = rng.uniform(robot.lower, robot.upper, size=(n, robot.dof))
    q_start = rng.uniform(robot.lower, robot.upper, size=(n, robot.dof))
    targets = np.array([robot.fk(q) for q in q_target])
    return q_target, q_start, targets


def errors(robot, target, q):
    """(position error, rotation error, within limits) of an answer, from ikgen's generated FK."""
    if q is None:
        return math.inf, math.inf, False
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (robot.dof,) or not np.all(np.isfinite(q)):
        return math.inf, math.inf, False
    F = robot.fk(q)
    if robot.task == "pose":
        return (float(np.linalg.norm(F[:3, 3] - target[:3, 3])), rotation_error(target[:3, :3], F[:3, :3]),
                robot.within_limits(q))
    return float(np.linalg.norm(F - target)), 0.0, robot.within_limits(q)


def summarise(robot, targets, answers, times, iterations):
    errs = [errors(robot, t, q) for t, q in zip(targets, answers)]
    out = {}
    for name, (tp, tr) in TOLS.items():
        out[f"success_{name}"] = 100.0 * float(np.mean([p < tp and r < tr and lim for p, r, lim in errs]))
    out["within_limits"] = 100.0 * float(np.mean([lim for _, _, lim in errs]))
    t = np.asarray(times)
    out["median_s"] = float(np.median(t))
    out["p95_s"] = float(np.percentile(t, 95))
    out["mean_s"] = float(np.mean(t))
    its = [i for i in iterations if i is not None]
    out["mean_iterations"] = float(np.mean(its)) if len(its) == len(iterations) and its else None
    return out


# -- solvers ---------------------------------------------------------------------------------------------
# Each solver: setup(robot, ctx) -> object with prep(k) -> args (untimed conversions),
# call(*args) -> raw (the one timed library call), post(raw) -> (q or None, iterations or None).
class IkgenFacade:
    label = "ikgen `robot.ik` (facade, tol=1e-10)"

    def __init__(self, robot, ctx):
        self.robot, self.ctx = robot, ctx

    def prep(self, k):
        return self.ctx["targets"][k], self.ctx["starts"][k]

    def call(self, target, q0):
        return self.robot.ik(target, q0=q0, tol=1e-10)

    def post(self, res):
        return res.q, res.iterations


class IkgenFacadeRest(IkgenFacade):
    label = "ikgen `robot.ik`, rest=mid-limits (null-space refinement)"

    def __init__(self, robot, ctx):
        super().__init__(robot, ctx)
        self.rest = 0.5 * (robot.lower + robot.upper)

    def call(self, target, q0):
        return self.robot.ik(target, q0=q0, tol=1e-10, rest=self.rest)


class IkgenFacadeLocked(IkgenFacade):
    label = "ikgen `robot.ik`, last joint locked (at its value in the target's configuration)"

    def prep(self, k):
        name = self.robot.joint_names[-1]
        return self.ctx["targets"][k], self.ctx["starts"][k], {name: float(self.ctx["q_target"][k][-1])}

    def call(self, target, q0, locked):
        return self.robot.ik(target, q0=q0, tol=1e-10, locked=locked)


class IkgenFacadeNumeric(IkgenFacade):
    label = "ikgen `robot.ik`, closed_form=False (numeric starts only)"

    def call(self, target, q0):
        return self.robot.ik(target, q0=q0, tol=1e-10, closed_form=False)


class IkgenSolver(IkgenFacade):
    label = "ikgen `solver(target, q0)`, solver = `robot.solver(tol=1e-10)` (options bound once)"

    def __init__(self, robot, ctx):
        super().__init__(robot, ctx)
        self.solver = robot.solver(tol=1e-10)

    def call(self, target, q0):
        return self.solver(target, q0)


class IkgenInto(IkgenFacade):
    label = "ikgen `robot.ik_into(target, q0, q_out, options)` (no allocation)"

    def __init__(self, robot, ctx):
        super().__init__(robot, ctx)
        self.options, self.q_out = ikgen.IKOptions(tol=1e-10), np.empty(robot.dof)

    def call(self, target, q0):
        return self.robot.ik_into(target, q0, self.q_out, self.options)

    def post(self, status):
        return self.q_out.copy(), None


class IkgenTwin(IkgenFacade):
    label = "ikgen `robot.ik` on the compiled twin (`ikgen compile`)"

    def __init__(self, robot, ctx):
        from ikgen.runtime.twin import load_twin

        try:  # compiles the twin into the cache first when it is missing (untimed)
            twin = load_twin(robot.module.__file__)
        except ikgen.IkgenError as exc:
            raise Unavailable(str(exc)) from None
        super().__init__(twin.robot, ctx)


class IkgenRaw:
    label = "ikgen raw `module.solve_into` through numba's dispatcher (preallocated)"

    def __init__(self, robot, ctx):
        self.robot, self.ctx = robot, ctx
        # the arrays robot.ik passes for the default options (params[4:]: a position-only mask)
        _, self.params, self.iparams = robot.prepare(ctx["targets"][0])
        self.params = self.params.copy()
        self.q_out = np.empty(robot.dof)
        self.ws = np.empty(robot.module.WORKSPACE_SIZE)  # ws[:8] receives the info vector
        self.info = self.ws[:8]
        self.hist = np.empty((0, robot.dof + 1))
        self.solve_into = robot.module.solve_into

    def prep(self, k):
        return self.ctx["targets"][k], self.ctx["starts"][k]  # rows of C-contiguous arrays

    def call(self, target, q0):
        self.solve_into(target, q0, self.params, self.iparams, self.q_out, self.ws, self.hist)

    def post(self, _):
        return self.q_out.copy(), int(self.info[1])


class IkgenRawEntry(IkgenRaw):
    label = "ikgen raw: compiled entry point of `module.solve_into` (no numba dispatcher)"

    def __init__(self, robot, ctx):
        super().__init__(robot, ctx)
        dispatcher = robot.module.solve_into
        args = (ctx["targets"][0], ctx["starts"][0], self.params, self.iparams, self.q_out, self.ws, self.hist)
        dispatcher(*args)  # compiles or loads the signature the calls below use
        overloads = getattr(dispatcher, "overloads", None)  # None: NUMBA_DISABLE_JIT
        compiled = overloads.get(tuple(dispatcher.typeof_pyval(a) for a in args)) if overloads else None
        if compiled is None:
            raise Unavailable("solve_into has no compiled overload for these argument types")
        self.solve_into = compiled.entry_point


class IkgenRawAt(IkgenRaw):
    label = "ikgen raw: compiled entry point of `module.solve_at` (params, iparams, ws by address; what the facade calls)"

    def __init__(self, robot, ctx):
        super().__init__(robot, ctx)
        dispatcher = getattr(robot.module, "solve_at", None)
        if dispatcher is None:
            raise Unavailable("this generated module has no solve_at")
        self.iparams = np.ascontiguousarray(self.iparams)
        self.at = (self.params.ctypes.data, self.params.shape[0], self.iparams.ctypes.data, self.iparams.shape[0],
                   self.ws.ctypes.data)
        args = (ctx["targets"][0], ctx["starts"][0], self.q_out) + self.at
        dispatcher(*args)
        overloads = getattr(dispatcher, "overloads", None)
        compiled = overloads.get(tuple(dispatcher.typeof_pyval(a) for a in args)) if overloads else None
        if compiled is None:
            raise Unavailable("solve_at has no compiled overload for these argument types")
        self.solve_at = compiled.entry_point

    def call(self, target, q0):
        params_at, params_size, iparams_at, iparams_size, ws_at = self.at
        return self.solve_at(target, q0, self.q_out, params_at, params_size, iparams_at, iparams_size, ws_at)


def _pose_quat(R):
    """(qx, qy, qz, qw) of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        return (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
    q = [0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (R[j, i] + R[i, j]) / s
    q[k] = (R[k, i] + R[i, k]) / s
    w = (R[k, j] - R[j, k]) / s
    return q[0], q[1], q[2], w


def _peer_pose(robot, ctx, k):
    """The 4x4 pose a peer is asked for: the target itself, or for the planar 2R (x, y) the point
    at z = 0 with the rotation of the target configuration (only pytracik needs the rotation)."""
    target = ctx["targets"][k]
    if robot.task == "pose":
        return target
    T = np.eye(4)
    T[:robot.task_dim, 3] = target
    a = float(np.sum(ctx["q_target"][k]))
    T[:3, :3] = [[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]]
    return T


class RtbLM:
    label = "roboticstoolbox `ik_LM` tol=5e-13"
    slimit = 100

    def __init__(self, robot, ctx):
        try:
            import roboticstoolbox as rtb
            from roboticstoolbox.models.URDF.URDFRobot import URDF_file
        except Exception as exc:  # noqa: BLE001 - any import failure means "not available"
            raise Unavailable(f"roboticstoolbox not importable: {exc!r}") from None
        urdf_only(ctx, "roboticstoolbox")
        self.robot, self.ctx = robot, ctx
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            elinks, name, _ = URDF_file(os.path.abspath(ctx["urdf"]))
            self.rtb = rtb.Robot(elinks, name=name)
        self.base, self.tip = ctx["base"], ctx["tip"]
        self.mask = None if robot.task == "pose" else np.array([1.0, 1.0, 0, 0, 0, 0])
        _check_peer_fk(robot, lambda q: self.rtb.fkine(q, end=self.tip, start=self.base).A, "roboticstoolbox")

    def prep(self, k):
        return _peer_pose(self.robot, self.ctx, k), self.ctx["starts"][k]

    def call(self, T, q0):
        return self.rtb.ik_LM(T, end=self.tip, start=self.base, q0=q0, tol=5e-13, slimit=self.slimit,
                              mask=self.mask)

    def post(self, sol):
        return np.asarray(sol.q)[:self.robot.dof], int(sol.iterations)


class RtbLMSingle(RtbLM):
    label = "roboticstoolbox `ik_LM` tol=5e-13, single start (slimit=1)"
    slimit = 1


class TracIK:
    label = "pytracik (TRAC-IK, Speed, timeout 5 ms, eps 1e-5)"
    timeout = 0.005

    def __init__(self, robot, ctx):
        try:
            import pytracik
        except Exception as exc:  # noqa: BLE001
            raise Unavailable(f"pytracik not importable: {exc!r}") from None
        urdf_only(ctx, "pytracik")
        self.pytracik = pytracik
        self.robot, self.ctx = robot, ctx
        with open(ctx["urdf"], encoding="utf-8") as fh:
            text = fh.read()
        self.solver = pytracik.TRAC_IK(ctx["base"], ctx["tip"], text, self.timeout, 1e-5, pytracik.SolveType.Speed)
        if pytracik.get_num_joints(self.solver) != robot.dof:
            raise Unavailable(f"pytracik sees {pytracik.get_num_joints(self.solver)} joints, ikgen {robot.dof}")
        lo = np.array(pytracik.get_joint_lower_bounds(self.solver))
        hi = np.array(pytracik.get_joint_upper_bounds(self.solver))
        self.limits_as_parsed = (lo.tolist(), hi.tolist())
        if np.max(np.abs(lo - robot.lower)) > 1e-6 or np.max(np.abs(hi - robot.upper)) > 1e-6:
            # pytracik misreads some URDF limits (the Panda's come back as 0); give it the URDF's own
            note = (f"pytracik parsed the joint limits of {robot.name} as lower={np.round(lo, 4).tolist()} "
                                f"upper={np.round(hi, 4).tolist()}; the URDF limits were set with set_joint_limits")
            if note not in ctx["notes"]:
                ctx["notes"].append(note)
            pytracik.set_joint_limits(self.solver, list(robot.lower), list(robot.upper))

        def fk(q):
            return np.asarray(pytracik.fk(self.solver, np.asarray(q, dtype=np.float64)))
        _check_peer_fk(robot, fk, "pytracik")

    def prep(self, k):
        T = _peer_pose(self.robot, self.ctx, k)
        qx, qy, qz, qw = _pose_quat(T[:3, :3])
        return self.ctx["starts"][k], T[0, 3], T[1, 3], T[2, 3], qx, qy, qz, qw

    def call(self, *args):
        return self.pytracik.ik(self.solver, *args)

    def post(self, r):
        return (np.asarray(r[1:]) if r[0] >= 0 else None), None


class TracIK1ms(TracIK):
    label = "pytracik, timeout 1 ms"
    timeout = 0.001


def urdf_path_to(urdf, base, tip):
    """Alternating [link, joint, link, ...] from base to tip, read from the URDF."""
    parent_of = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        parent_of[j.find("child").get("link")] = (j.get("name"), j.find("parent").get("link"))
    path, link = [tip], tip
    while link != base:
        joint, link = parent_of[link]
        path[:0] = [link, joint]
    return path


class Ikpy:
    label = "ikpy (scipy least squares)"

    def __init__(self, robot, ctx):
        try:
            import ikpy.chain
        except Exception as exc:  # noqa: BLE001
            raise Unavailable(f"ikpy not importable: {exc!r}") from None
        urdf_only(ctx, "ikpy")
        self.robot, self.ctx = robot, ctx
        path = urdf_path_to(ctx["urdf"], ctx["base"], ctx["tip"])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            full = ikpy.chain.Chain.from_urdf_file(ctx["urdf"], base_elements=path)
            names = [link.name for link in full.links]
            last = names.index(path[-2])  # the joint into the tip link; ikpy walks on past it
            links = full.links[:last + 1]
            mask = [getattr(link, "joint_type", "fixed") in ("revolute", "prismatic", "continuous") for link in links]
            self.chain = ikpy.chain.Chain(links, active_links_mask=mask)
        self.mask = np.array(mask)
        if self.mask.sum() != robot.dof:
            raise Unavailable(f"ikpy chain has {self.mask.sum()} active joints, ikgen {robot.dof}")

        def fk(q):
            full_q = np.zeros(len(self.mask))
            full_q[self.mask] = q
            return self.chain.forward_kinematics(full_q)
        _check_peer_fk(robot, fk, "ikpy")

    def prep(self, k):
        full_q = np.zeros(len(self.mask))
        full_q[self.mask] = self.ctx["starts"][k]
        T = _peer_pose(self.robot, self.ctx, k)
        return T, full_q

    def call(self, T, full_q):
        if self.robot.task == "pose":
            return self.chain.inverse_kinematics(T[:3, 3], T[:3, :3], orientation_mode="all", initial_position=full_q)
        return self.chain.inverse_kinematics(T[:3, 3], initial_position=full_q)

    def post(self, q):
        return np.asarray(q)[self.mask], None


def pinocchio_chain(pin, urdf, base, tip, dof, text=None, mjcf=None):
    """pinocchio's model of the URDF (a file, or its text) with every joint off the base -> tip
    path locked at neutral (e.g. the Panda's fingers), or of an MJCF file (pinocchio's own MJCF
    parser; frames for bodies and sites); Unavailable unless it has dof joints."""
    if mjcf is not None:
        model = pin.buildModelFromMJCF(mjcf)
        keep = _mjcf_chain_joints(model, tip)
    else:
        model = pin.buildModelFromXML(text) if text is not None else pin.buildModelFromUrdf(urdf)
        keep = set(urdf_path_to(urdf, base, tip)[1::2])
    lock = [model.getJointId(model.names[i]) for i in range(1, model.njoints) if model.names[i] not in keep]
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    if model.nq != dof:
        raise Unavailable(f"pinocchio model has nq={model.nq}, ikgen {dof}")
    return model


def _mjcf_chain_joints(model, tip):
    """The names of the joints from pinocchio's root to the tip frame."""
    joint, names = model.frames[model.getFrameId(tip)].parentJoint, set()
    while joint > 0:
        names.add(model.names[joint])
        joint = model.parents[joint]
    return names


class PinocchioDLS:
    label = "pinocchio DLS loop in Python (no limits, as in the docs)"
    IT_MAX, DT, DAMP, EPS = 1000, 1.0, 1e-6, 1e-10
    clamp = False

    def __init__(self, robot, ctx):
        try:
            import pinocchio as pin
        except Exception as exc:  # noqa: BLE001
            raise Unavailable(f"pinocchio not importable: {exc!r}") from None
        self.pin, self.robot, self.ctx = pin, robot, ctx
        model = pinocchio_chain(pin, ctx["urdf"], ctx["base"], ctx["tip"], robot.dof, mjcf=ctx.get("mjcf"))
        self.model, self.data = model, model.createData()
        self.fid = model.getFrameId(ctx["tip"])
        pin.framesForwardKinematics(model, self.data, pin.neutral(model))
        self.oMbase = self.data.oMf[model.getFrameId(ctx["base"])].copy()
        self.lower, self.upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
        self.dims = robot.task_dim if robot.task != "pose" else 6

        def fk(q):
            pin.framesForwardKinematics(model, self.data, np.asarray(q, dtype=np.float64))
            return (self.oMbase.inverse() * self.data.oMf[self.fid]).homogeneous
        _check_peer_fk(robot, fk, "pinocchio")

    def prep(self, k):
        T = _peer_pose(self.robot, self.ctx, k)
        return self.oMbase * self.pin.SE3(T[:3, :3].copy(), T[:3, 3].copy()), self.ctx["starts"][k].copy()

    def call(self, oMdes, q):
        pin, model, data, fid = self.pin, self.model, self.data, self.fid
        eye = np.eye(self.dims)
        for i in range(self.IT_MAX):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacement(model, data, fid)
            if self.dims == 6:  # the loop of pinocchio's inverse-kinematics example, on a frame
                iMd = data.oMf[fid].actInv(oMdes)
                err = pin.log(iMd).vector
                if np.linalg.norm(err) < self.EPS:
                    return q, i
                J = pin.computeFrameJacobian(model, data, q, fid)
                J = -np.dot(pin.Jlog6(iMd.inverse()), J)
            else:  # position only (planar 2R: x, y)
                err = (data.oMf[fid].translation - oMdes.translation)[:self.dims]
                if np.linalg.norm(err) < self.EPS:
                    return q, i
                J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:self.dims]
            v = -J.T.dot(np.linalg.solve(J.dot(J.T) + self.DAMP * eye, err))
            q = pin.integrate(model, q, v * self.DT)
            if self.clamp:
                q = np.clip(q, self.lower, self.upper)
        return q, self.IT_MAX

    def post(self, r):
        return r[0], r[1]


class PinocchioDLSClamp(PinocchioDLS):
    label = "pinocchio DLS loop in Python + joint-limit clamp"
    clamp = True


def _check_peer_fk(robot, fk, who, count=3, tol=1e-6):
    """The peer must describe the same chain as ikgen: compare FK at a few random q."""
    rng = np.random.default_rng(12345)
    for _ in range(count):
        q = robot.random_q(rng)
        T = np.asarray(fk(q))
        F = robot.fk(q)
        if robot.task == "pose":
            d = max(np.max(np.abs(T[:3, 3] - F[:3, 3])), np.max(np.abs(T[:3, :3] - F[:3, :3])))
        else:
            d = np.max(np.abs(T[:robot.task_dim, 3] - F))
        if not d < tol:
            raise Unavailable(f"{who}'s FK differs from ikgen's by {d:.3g} (not the same chain/frames)")


# -- the naive baselines -------------------------------------------------------------------------------
def numpy_lm(fkj, target, task, q0, lower, upper, continuous, rng, tol=1e-10, max_iter=500, max_restarts=50,
             attempt_iter=50, lambda0=0.1, step_max=3.0):
    """The damped least-squares (Levenberg-Marquardt) loop of ikgen.runtime.loop, in numpy: adaptive
    damping relative to max diag(J^T J), step clamp, projection onto the limits, stall detection,
    random restarts. fkj(q) -> (F, J). Returns (q, iterations)."""
    two_pi = 2 * math.pi

    def project(q):
        q = np.where(continuous, q - two_pi * np.floor((q + math.pi) / two_pi), np.clip(q, lower, upper))
        return q

    def residual(F):
        if task == "pose":
            e = np.empty(6)
            e[:3] = target[:3, 3] - F[:3, 3]
            e[3:] = rotation_log_np(target[:3, :3] @ F[:3, :3].T)
            return e, max(np.linalg.norm(e[:3]), np.linalg.norm(e[3:]))
        e = target - F
        return e, float(np.max(np.abs(e)))

    q = project(np.array(q0, dtype=np.float64))
    n = q.shape[0]
    total, restarts = 0, 0
    best_q, best = q.copy(), math.inf
    while True:
        F, J = fkj(q)
        e, err = residual(F)
        lam, recent = None, []
        for _ in range(attempt_iter):
            if err < best:
                best, best_q = err, q.copy()
            if err < tol or total >= max_iter:
                break
            if len(recent) >= 3 and err > 0.9 * recent[-3]:
                break
            recent.append(err)
            total += 1
            A = J.T @ J
            g = J.T @ e
            E = e @ e
            if lam is None:
                scale = max(float(np.max(np.diag(A))), 1e-30)
                lam = lambda0 * scale
            accepted = False
            while lam < 1e12 * scale:
                try:
                    dq = np.linalg.solve(A + lam * np.eye(n), g)
                except np.linalg.LinAlgError:
                    lam *= 10.0
                    continue
                big = np.max(np.abs(dq))
                if big > step_max:
                    dq *= step_max / big
                qt = project(q + dq)
                Ft, Jt = fkj(qt)
                et, errt = residual(Ft)
                if np.isfinite(errt) and et @ et < E:
                    q, J, e, err = qt, Jt, et, errt
                    lam = max(lam * 0.1, 1e-15 * scale)
                    accepted = True
                    break
                lam *= 10.0
            if not accepted:
                break
        if err < best:
            best, best_q = err, q.copy()
        if best < tol or total >= max_iter or restarts >= max_restarts:
            return best_q, total
        restarts += 1
        q = project(rng.uniform(lower, upper))


class _Baseline:
    def __init__(self, robot, ctx):
        self.robot, self.ctx = robot, ctx
        self.fkj = self.make_fkj(robot, ctx)

    def prep(self, k):
        return self.ctx["targets"][k], self.ctx["starts"][k], np.random.default_rng([7, k])

    def call(self, target, q0, rng):
        r = self.robot
        return numpy_lm(self.fkj, target, r.task, q0, r.lower, r.upper, r.continuous, rng)

    def post(self, r):
        return r


class SympyBaseline(_Baseline):
    label = "naive: sympy.lambdify FK+J + numpy LM loop"

    @staticmethod
    def make_fkj(robot, ctx):
        import sympy as sp
        from ikgen.symbolic.model import build_model

        t0 = time.perf_counter()
        model = build_model(ikgen.read_spec(ctx["path"]))
        f = sp.lambdify([list(model.q)], [list(model.task_values), model.jacobian.tolist()], "numpy")
        ctx["notes"].append(f"sympy baseline for {robot.name}: build_model + lambdify took "
                            f"{time.perf_counter() - t0:.1f} s (not in the per-solve times)")
        pose = robot.task == "pose"

        def fkj(q):
            values, J = f(q)
            J = np.array(J, dtype=np.float64)
            if pose:
                v = np.asarray(values, dtype=np.float64)
                F = np.eye(4)
                F[:3, :3] = v[:9].reshape(3, 3)
                F[:3, 3] = v[9:12]
                return F, J
            return np.array(values, dtype=np.float64), J
        return fkj


class FiniteDiffBaseline(_Baseline):
    label = "naive: finite-difference J of generated FK + numpy LM loop"
    H = 1e-6

    @staticmethod
    def make_fkj(robot, ctx):
        fk_kernel = robot.module.fk
        shape = (4, 4) if robot.task == "pose" else (robot.task_dim,)
        pose = robot.task == "pose"
        n, m, h = robot.dof, robot.task_dim, FiniteDiffBaseline.H

        def fk(q):
            out = np.empty(shape)
            fk_kernel(q, out)
            return out

        def fkj(q):
            F = fk(q)
            J = np.empty((m, n))
            for i in range(n):
                qp, qm = q.copy(), q.copy()
                qp[i] += h
                qm[i] -= h
                Fp, Fm = fk(qp), fk(qm)
                if pose:  # geometric Jacobian: dp/dq_i and vee(log(R+ R-^T)) / 2h
                    J[:3, i] = (Fp[:3, 3] - Fm[:3, 3]) / (2 * h)
                    J[3:, i] = rotation_log_np(Fp[:3, :3] @ Fm[:3, :3].T) / (2 * h)
                else:
                    J[:, i] = (Fp - Fm) / (2 * h)
            return F, J
        return fkj


def run_solver(cls, robot, ctx, n, quiet=False):
    """-> {"tight": summary, "interleaved": summary, "ratio": interleaved / tight median} or raises
    Unavailable. A progress line per block on a terminal (never in the timed call)."""
    solver = cls(robot, ctx)
    solver.ctx = dict(ctx, **ctx["warm"])  # warm-up on problems outside the measured set
    for k in range(len(ctx["warm"]["targets"])):
        solver.post(solver.call(*solver.prep(k)))
    solver.ctx = ctx
    with Progress(f"{robot.name}: {cls.label}", enabled=not quiet) as progress:
        def prep(k):
            if k % BLOCK == 0:
                progress(k, n)
            return solver.prep(k)
        res = time_both(prep, solver.call, solver.post, n, ctx["interleave"])
    out = {}
    for mode, (times, outs) in res.items():
        out[mode] = summarise(robot, ctx["targets"][:n], [q for q, _ in outs], times, [it for _, it in outs])
    out["ratio"] = out["interleaved"]["median_s"] / out["tight"]["median_s"]
    return out


def _success(r, tol):
    """Success % of the tight pass; both when the interleaved pass differs (time-budgeted solvers)."""
    a, b = r["tight"][f"success_{tol}"], r["interleaved"][f"success_{tol}"]
    return _common.fmt(a) if a == b else f"{_common.fmt(a)} / {_common.fmt(b)}"


def solver_table(rows, n):
    """(header, rows) of the per-robot table: both protocols side by side, ratios within each."""
    ref = dict(rows)[IkgenFacade.label] if IkgenFacade.label in dict(rows) else rows[0][1]
    header = ["solver", "success % (1e-5)", "success % (1e-9)", "tight median µs", "interleaved median µs",
              "interleaved / tight", "tight p95 µs", "interleaved p95 µs", "mean iterations",
              "tight / ikgen tight", "interleaved / ikgen interleaved"]
    table = []
    for label, r in rows:
        t, i = r["tight"], r["interleaved"]
        table.append((label + (f" (N={r['n']})" if r["n"] != n else ""), _success(r, "1e-5"), _success(r, "1e-9"),
                      _common.fmt_us(t["median_s"]), _common.fmt_us(i["median_s"]), f"{r['ratio']:.2f}",
                      _common.fmt_us(t["p95_s"]), _common.fmt_us(i["p95_s"]), _common.fmt(t["mean_iterations"]),
                      f"{t['median_s'] / ref['tight']['median_s']:.2f}",
                      f"{i['median_s'] / ref['interleaved']['median_s']:.2f}"))
    return header, table


def batch_throughput(robot, ctx):
    targets, starts = ctx["targets"], ctx["starts"]
    robot.ik_batch(ctx["warm"]["targets"], q0=ctx["warm"]["starts"])  # compile / load outside the count
    t0 = time.perf_counter()
    res = robot.ik_batch(targets, q0=starts)
    dt = time.perf_counter() - t0
    out = summarise(robot, targets, list(res.q), [dt / len(targets)] * len(targets), list(res.iterations))
    out.update(total_s=dt, solves_per_s=len(targets) / dt, threads=_threads())
    return out


def _threads():
    import numba

    return numba.get_num_threads()


def robot_files(names):
    files = sorted((ROOT / "robots").glob("*.yaml"))
    import yaml

    out = []
    for path in files:
        name = yaml.safe_load(path.read_text())["name"]
        if not names or name in names:
            out.append((name, path))
    order = {"ur5_urdf": 0, "panda_urdf": 1, "planar2r": 2}
    return sorted(out, key=lambda t: (order.get(t[0], 3), t[0]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=500, help="problems per robot (default 500)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--robots", nargs="*", default=None, help="robot names (default: every robots/*.yaml)")
    ap.add_argument("--skip-peers", action="store_true")
    ap.add_argument("--skip-baselines", action="store_true")
    ap.add_argument("--no-compiled", action="store_true", help="skip the compiled twins (no C compiler)")
    ap.add_argument("--baseline-n", type=int, default=100,
                    help="problems for the naive baselines on the robots other than the UR5, Panda and "
                         "planar 2R (default 100: they are slow); on those three they get --n")
    ap.add_argument("--out", default=None, help="results folder (default benchmarks/results)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    ap.add_argument("--only", nargs="*", default=None,
                    help="time only the rows whose label contains one of these words (e.g. ikgen roboticstoolbox)")
    args = ap.parse_args(argv)
    n = args.n

    report = _common.Report("ik", "IK: ikgen against peers (protocol of benchmarks/PROTOCOL.md)")
    t_script = time.perf_counter()
    notes = []
    tmp = tempfile.mkdtemp(prefix="ikgen-bench-ik-")
    planar_urdf = os.path.join(tmp, "planar2r.urdf")
    with open(planar_urdf, "w", encoding="utf-8") as fh:
        fh.write(PLANAR2R_URDF)
    results = {}
    interleave = Interleave(args.seed)
    if not args.no_compiled:  # compile the twins first: a 30 s compile right before a timed row slows it
        for name, path in robot_files(args.robots):  # (this shared machine runs slower for a minute after load)
            if name in PEER_ROBOTS:
                try:
                    ikgen.load(path, compiled=True)
                except ikgen.IkgenError as exc:
                    notes.append(f"compiled twin of {name}: {exc}")
    for name, path in robot_files(args.robots):
        t_robot = time.perf_counter()
        robot = ikgen.load(path)
        q_target, q_start, targets = problems(robot, n, args.seed)
        wq, ws, wt = problems(robot, WARMUP, args.seed + 1000)
        ctx = {"path": str(path), "targets": targets, "starts": q_start, "q_target": q_target, "notes": notes,
               "warm": {"targets": wt, "starts": ws, "q_target": wq}, "interleave": interleave}
        solvers = [IkgenFacade, IkgenSolver, IkgenInto, IkgenRaw, IkgenRawEntry, IkgenRawAt]
        if robot.dof == 7:  # the answer choice of redundant arms (docs/redundancy.md)
            solvers += [IkgenFacadeRest, IkgenFacadeLocked]
        if getattr(robot.module, "CLOSED_FORM", None):
            solvers.append(IkgenFacadeNumeric)
        if name in PEER_ROBOTS and not args.skip_peers:
            urdf, base, tip = PEER_ROBOTS[name]
            ctx.update(urdf=str(ROOT / urdf) if urdf else planar_urdf, base=base, tip=tip)
            solvers += [RtbLM, RtbLMSingle, TracIK, TracIK1ms, Ikpy, PinocchioDLS, PinocchioDLSClamp]
        if name in MJCF_PEER_ROBOTS and not args.skip_peers:
            mjcf, base, tip = MJCF_PEER_ROBOTS[name]
            ctx.update(urdf=None, mjcf=str(ROOT / mjcf), base=base, tip=tip)
            solvers += [RtbLM, TracIK, Ikpy, PinocchioDLS, PinocchioDLSClamp]
        if name in PEER_ROBOTS and not args.no_compiled:
            solvers.insert(6, IkgenTwin)
        if not args.skip_baselines:
            solvers += [SympyBaseline, FiniteDiffBaseline]
        rows, data = [], {"dof": robot.dof, "task": robot.task, "n": n, "solvers": {}}
        if args.only:
            solvers = [cls for cls in solvers if any(word in cls.label for word in args.only)]
        for cls in solvers:
            count = min(args.baseline_n, n) if issubclass(cls, _Baseline) and name not in PEER_ROBOTS else n
            try:
                row = run_solver(cls, robot, ctx, count, quiet=args.quiet)
                row["n"] = count
            except Unavailable as exc:
                msg = f"{cls.label} on {name}: skipped: {exc}"
                print(msg, flush=True)
                notes.append(msg)
                data["solvers"][cls.label] = {"skipped": str(exc)}
                continue
            except Exception as exc:  # noqa: BLE001 - a crashing peer must not stop the benchmark
                msg = f"{cls.label} on {name}: crashed: {exc!r}"
                print(msg, flush=True)
                traceback.print_exc(limit=3)
                notes.append(msg)
                data["solvers"][cls.label] = {"crashed": repr(exc)}
                continue
            data["solvers"][cls.label] = row
            rows.append((cls.label, row))
        try:
            data["batch"] = batch_throughput(robot, ctx)
        except Exception as exc:  # noqa: BLE001
            data["batch"] = {"crashed": repr(exc)}
        report.line(f"## {name} ({robot.dof} joints, task {robot.task}, N = {n})")
        report.line()
        report.table(*solver_table(rows, n))
        ref, rtb = dict(rows).get(IkgenFacade.label), dict(rows).get(RtbLM.label)
        if ref is not None:
            report.line(f"`robot.ik` interleaved / tight: {ref['ratio']:.2f}" + (
                        f"; roboticstoolbox `ik_LM` / `robot.ik`: {rtb['tight']['median_s'] / ref['tight']['median_s']:.1f}x "
                        f"tight, {rtb['interleaved']['median_s'] / ref['interleaved']['median_s']:.1f}x interleaved"
                        if rtb is not None else ""))
            report.line()
        b = data["batch"]
        if "solves_per_s" in b:
            report.line(f"`robot.ik_batch` of the same {n} problems ({b['threads']} threads): "
                        f"{b['solves_per_s']:,.0f} solves/s ({b['total_s'] * 1e3:.1f} ms in all); success "
                        f"{b['success_1e-5']:.1f} % (1e-5), {b['success_1e-9']:.1f} % (1e-9)")
        else:
            report.line(f"`robot.ik_batch`: {b}")
        report.line()
        data["wall_s"] = time.perf_counter() - t_robot
        results[name] = data
    info = _common.machine_info()
    overhead = clock_overhead(n, interleave)
    report.line("## Notes")
    report.line()
    report.line(f"- two protocols on the same problems: tight (calls back to back) and interleaved (each timed call "
                f"preceded by, outside the timed interval: {interleave.description}); the problems go in blocks of "
                f"{BLOCK}, each block timed in both protocols (tight first in even blocks, interleaved first in odd "
                f"ones); medians and 95th percentiles per call. The floor: a timed call of a Python function that "
                f"returns at once measures {overhead[0] * 1e9:.0f} ns tight, {overhead[1] * 1e9:.0f} ns interleaved.")
    report.line("- success = independent check with ikgen's generated FK: position < 1e-5 m and rotation < 1e-4 rad "
                "(column 1e-5), or both < 1e-9 (column 1e-9), and within the joint limits, from the tight pass (a "
                "second figure: the interleaved pass differed); times per single call, failures included, after "
                "warm-up.")
    report.line("- peers load the URDFs by path (robots/urdf/, the stripped copies of example-robot-data's files), "
                "and on the MJCF robots the MJCF file by path (pinocchio's own parser, pin.buildModelFromMJCF: "
                "the other peers read URDF only); "
                "planar 2R peers use a 2-joint URDF written by the script (unit links about z); their FK is checked "
                "against ikgen's before timing. pytracik is given the full pose for the planar 2R (it cannot mask "
                "orientation); its quaternion is computed outside the timed call.")
    report.line(f"- pinocchio loop: pinocchio's inverse-kinematics example on the tip frame (log6 error, Jlog6, "
                f"v = -J^T (J J^T + damp I)^-1 err) with DT={PinocchioDLS.DT} (docs: 0.1), damp={PinocchioDLS.DAMP} "
                f"(docs: 1e-12), eps={PinocchioDLS.EPS} on |err| (docs: 1e-4), IT_MAX={PinocchioDLS.IT_MAX}; the docs' "
                "loop ignores joint limits; the '+ clamp' row clips q to the limits after each step (which stalls "
                "the loop at the limits: it has no projection-aware step).")
    report.line("- pytracik: the same URDF, Speed mode, eps 1e-5 (its default; TRAC-IK's own check, so the 1e-9 column "
                "cannot pass). Its times on this machine are odd: many calls that succeed still return only after "
                "~4 ms (UR5 with the 5 ms timeout, the Panda even with a 1 ms timeout), where TRAC-IK's README reports "
                "0.36 ms (UR5) and 0.50 ms (Panda) on average; the row with timeout 1 ms is there to show it.")
    report.line("- naive baselines: the LM loop of ikgen.runtime.loop ported to numpy (max_iter 500, 50 restarts, "
                "tol 1e-10), with FK+J from sympy.lambdify of ikgen's model, or from central differences (h=1e-6) "
                "of the generated FK kernel.")
    for note in notes:
        report.line(f"- {note}")
    for line in _common.machine_lines(info):
        report.line(line)
    report.line(f"- wall time of the script: {time.perf_counter() - t_script:.0f} s")
    report.save({"benchmark": "ik", "argv": sys.argv[1:], "n": n, "seed": args.seed, "tolerances": TOLS,
                 "protocols": {"interleave": interleave.description, "block": BLOCK,
                               "clock_overhead_s": {"tight": overhead[0], "interleaved": overhead[1]}},
                 "machine": info, "robots": results, "notes": notes}, args.out)


if __name__ == "__main__":
    main()
