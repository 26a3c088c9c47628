"""Pictures of IK: watch Newton-Raphson move the arm, as in the lecture.

The lecture draws, at every iteration, the arm (``plot([0 a1*cos(th1) mu_e(1)], ...,
'b-o')``), the target as a red star (``'r*'``), the base as a black square (``'ks'``) on equal
axes at +-(a1 + a2), with a grid. :func:`solve_figure` draws all iterates of one
``robot.ik(..., history=True)`` run on one figure (early ones faded, the last one bold) next to
the task error per iteration on a log scale, where quadratic convergence shows as the number of
correct digits doubling. :func:`animate` writes the same run as a GIF, one frame per iterate.

matplotlib is an optional extra (``pip install 'ikgen[plot]'``); figures are built on the Agg
canvas (no display, no pyplot state), so this works on servers and in tests. Every function
returns a :class:`matplotlib.figure.Figure`; :func:`save` writes one with one-line errors.
"""
from __future__ import annotations

import os

import numpy as np

from ikgen.errors import IkgenError, SolverInputError

MISSING = "matplotlib is needed for plots: pip install 'ikgen[plot]'"

ARM = "#0000ff"        # the lecture's 'b-o'
TARGET = "#ff0000"     # 'r*'
BASE = "#000000"       # 'ks'
PATH = "#808080"       # the tool's path over the iterates
ERROR_LINE = "#1b7837"  # green: no red or blue in the error panel, so pixel checks stay unambiguous
ERROR_FLOOR = 1e-16    # zero errors are drawn here on the log scale


def require():
    """Import matplotlib (Agg canvas) or raise the one-line install hint. -> matplotlib module"""
    try:
        import matplotlib
        from matplotlib.backends import backend_agg  # noqa: F401
        from matplotlib.figure import Figure  # noqa: F401
    except ImportError:
        raise IkgenError(MISSING) from None
    return matplotlib


def _figure(figsize):
    require()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def check_path(path, gif=False):
    """Raise a one-line error now (before any long work) when ``path`` cannot be a picture."""
    require()
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    path = os.fspath(path)
    suffix = os.path.splitext(path)[1].lower().lstrip(".")
    if gif:
        if suffix != "gif":
            raise IkgenError(f"{path}: animations are written as GIF; name the file *.gif")
    else:
        supported = FigureCanvasAgg.get_supported_filetypes()
        if suffix not in supported:
            raise IkgenError(f"{path}: unsupported image type '.{suffix}'; use one of "
                             f"{', '.join('.' + s for s in sorted(supported))}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise IkgenError(f"{path}: cannot write: folder {folder} does not exist")
    return path


def save(fig, path, dpi=100):
    """Write ``fig`` (type from the suffix: .png, .svg, .pdf ...). Errors name the file. -> path"""
    path = check_path(path)
    suffix = os.path.splitext(path)[1].lower().lstrip(".")
    try:
        fig.savefig(path, dpi=dpi, metadata=_metadata(suffix))
    except OSError as exc:
        raise IkgenError(f"{path}: cannot write: {exc.strerror or exc}") from None
    return path


def _metadata(suffix):
    # no matplotlib version / date in the file, so remade pictures only change when they look different
    return {"Software": None} if suffix == "png" else None


# -- geometry ---------------------------------------------------------------------------------------
def _points(robot, q):
    if robot.module.POINTS_SHAPE[0] == 0:  # an FK-expression robot whose file names no points
        raise IkgenError(f"robot '{robot.name}' ({robot.source}): has no points to draw; add a points: "
                         "section to its robot file (point name: [x, y] or [x, y, z] expressions of the "
                         "joints, from the base to the tool)")
    pts = np.asarray(robot.points(q), dtype=float)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise IkgenError(f"robot '{robot.name}': points have shape {pts.shape}; plots need (k, 2) or (k, 3)")
    return pts


def _reach(robot, extra_q=(), samples=256, seed=0):
    """How far the chain gets from its base, for the axis limits. Planar arms: the summed segment
    lengths (constant for revolute chains: a1 + a2 for the lecture arm, its axis([-(a1+a2) ...]));
    spatial arms: the farthest point seen over sampled configurations (a tighter 3-D box)."""
    rng = np.random.default_rng(seed)
    qs = [robot.random_q(rng) for _ in range(samples)] + [np.asarray(q, dtype=float) for q in extra_q]
    best = 0.0
    for q in qs:
        pts = _points(robot, q)
        best = max(best, float(np.linalg.norm(pts - pts[0], axis=1).max()))
        if pts.shape[1] == 2:
            best = max(best, float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()))
    return best if best > 0 else 1.0


def target_position(robot, target, dim):
    """Where to draw the target star: T[:3, 3] of a pose, the position of a position task, the
    x/y(/z) entries of a vector task. None when the task has no position (nothing is drawn)."""
    if target is None:
        return None
    try:
        t = np.asarray(target, dtype=float)
    except (TypeError, ValueError):
        raise SolverInputError(f"target: expected numbers, found {target!r}") from None
    if t.shape == (4, 4):
        p = t[:3, 3]
    elif robot.task in ("pose", "position"):
        if t.shape != (3,):
            raise SolverInputError(f"target: expected a position (3,) or a 4x4 pose, found shape {t.shape}")
        p = t
    else:
        names = tuple(robot.task_names)
        if t.shape != (len(names),):
            raise SolverInputError(f"target: expected {len(names)} values {names}, found shape {t.shape}")
        axes = [names.index(a) for a in ("x", "y", "z")[:dim] if a in names]
        if len(axes) == dim:
            p = t[axes]
        elif len(names) == dim:  # unnamed coordinates of the tool point
            p = t
        else:
            return None
    p = np.asarray(p, dtype=float)
    if p.shape[0] < dim:
        p = np.concatenate([p, np.zeros(dim - p.shape[0])])
    return p[:dim]


def _history(result):
    if getattr(result, "history", None) is None or len(result.history) == 0:
        raise SolverInputError("result has no history; solve with robot.ik(..., history=True) to plot the iterates")
    return np.asarray(result.history, dtype=float), np.asarray(result.history_error, dtype=float)


# -- drawing ----------------------------------------------------------------------------------------
def _arm_axes(fig, spec, dim):
    if dim == 3:
        ax = fig.add_subplot(spec, projection="3d")
        ax.computed_zorder = False  # keep target and base on top, as in 2-D
        return ax
    return fig.add_subplot(spec)


def _scene(robot, qs, target):
    """Points of every configuration in ``qs``, their dimension, the base, the target position
    and the half-width of the axes (reach, grown to include the target, plus 5 %)."""
    all_pts = [_points(robot, q) for q in qs]
    dim = all_pts[0].shape[1]
    base = all_pts[0][0]
    target_p = target_position(robot, target, dim)
    reach = _reach(robot, extra_q=qs)
    if target_p is not None:
        reach = max(reach, float(np.linalg.norm(target_p - base)))
    return all_pts, dim, base, target_p, 1.05 * reach


def _frame_axes(ax, base, reach, dim, title):
    lo, hi = base - reach, base + reach
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if dim == 3:
        from matplotlib.ticker import MaxNLocator

        ax.set_zlim(lo[2], hi[2])
        ax.set_zlabel("z")
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(5))
        ax.set_box_aspect((1, 1, 1))
    else:
        ax.set_aspect("equal", adjustable="box")
    ax.grid(True)
    ax.set_title(title, fontsize=10)


def _draw_arm(ax, pts, alpha=1.0, lw=2.5, ms=6, label=None):
    coords = [pts[:, j] for j in range(pts.shape[1])]
    return ax.plot(*coords, "-o", color=ARM, alpha=alpha, lw=lw, ms=ms, mfc=ARM, mec=ARM, label=label,
                   zorder=3)[0]


def _draw_markers(ax, base, target_p):
    # the lecture: plot(mu_a(1), mu_a(2), 'r*', 'markersize', 10); plot(0, 0, 'ks', 'markersize', 10)
    ax.plot(*[[v] for v in base], "s", color=BASE, ms=10, label="base", zorder=5)
    if target_p is not None:
        ax.plot(*[[v] for v in target_p], "*", color=TARGET, ms=16, mec=TARGET, label="target", zorder=6)


def _alphas(k):
    """Opacity per iterate: faded early ones, the last one opaque."""
    if k == 1:
        return np.ones(1)
    return np.concatenate([np.linspace(0.15, 0.55, k - 1), [1.0]])


def _draw_iterates(ax, all_pts, upto=None):
    k = len(all_pts) if upto is None else upto + 1
    alphas = _alphas(k)
    for i in range(k):
        last = i == k - 1
        _draw_arm(ax, all_pts[i], alpha=alphas[i], lw=2.5 if last else 1.2, ms=6 if last else 4,
                  label=f"iterate {i}" if last else ("start (iterate 0)" if i == 0 else None))
    if k > 1:  # the tool's path from iterate to iterate
        tool = np.array([p[-1] for p in all_pts[:k]])
        ax.plot(*[tool[:, j] for j in range(tool.shape[1])], ":", color=PATH, lw=1, zorder=2)


def _title(robot, result):
    return (f"{robot.name}: {result.status} after {result.iterations} iteration(s), "
            f"error {result.error:.2g}")


def _draw_error(ax, errors, tol=None):
    errors = np.asarray(errors, dtype=float)
    positive = errors[errors > 0]
    floor = min(ERROR_FLOOR, float(positive.min())) if positive.size else ERROR_FLOOR
    ax.semilogy(np.arange(len(errors)), np.maximum(errors, floor), "-o", color=ERROR_LINE, ms=4,
                label="task error")
    if tol is not None:
        ax.axhline(tol, color="#555555", ls="--", lw=1, label=f"tol {tol:g}")
    ax.set_xlabel("iteration")
    ax.set_ylabel("task error (log)")
    ax.set_title("error per iteration", fontsize=10)
    ax.grid(True, which="both", alpha=0.4)
    if len(errors) > 1:
        ax.set_xticks(np.arange(len(errors)) if len(errors) <= 20 else ax.get_xticks())
    ax.legend(loc="best", fontsize=8)


def solve_figure(result, robot, target, error_panel=True, tol=None):
    """The lecture's figure for one IK run: the arm at every iterate of ``result.history``
    (faded early, bold last), the target (red star) and the base (black square) on equal axes
    at +-reach with a grid; 3-D view for spatial arms. With ``error_panel`` a second panel shows
    the task error per iteration on a log scale (``tol`` draws the tolerance line)."""
    hist, errors = _history(result)
    all_pts, dim, base, target_p, reach = _scene(robot, hist, target)
    fig = _figure((11, 5) if error_panel else (6, 6))
    grid = fig.add_gridspec(1, 2 if error_panel else 1, width_ratios=[1, 1] if error_panel else None)
    ax = _arm_axes(fig, grid[0, 0], dim)
    _draw_iterates(ax, all_pts)
    _draw_markers(ax, base, target_p)
    _frame_axes(ax, base, reach, dim, _title(robot, result))
    ax.legend(loc="upper left" if dim == 3 else "lower left", fontsize=8)
    if error_panel:
        _draw_error(fig.add_subplot(grid[0, 1]), errors, tol=tol)
    return fig


def error_figure(result, tol=None):
    """Task error vs iteration on a log scale for one ``history=True`` run."""
    _, errors = _history(result)
    fig = _figure((6, 4))
    _draw_error(fig.add_subplot(1, 1, 1), errors, tol=tol)
    fig.axes[0].set_title(f"{result.status} after {result.iterations} iteration(s)", fontsize=10)
    return fig


def configuration_figure(robot, q, target=None):
    """One configuration ``q`` of ``robot``: links, joints, base (and the target when given)."""
    (pts,), dim, base, target_p, reach = _scene(robot, [q], target)
    fig = _figure((6, 6))
    ax = _arm_axes(fig, fig.add_gridspec(1, 1)[0, 0], dim)
    _draw_arm(ax, pts)
    _draw_markers(ax, pts[0], target_p)
    values = ", ".join(f"{n}={v:.3g}" for n, v in zip(robot.joint_names, np.asarray(q, dtype=float)))
    _frame_axes(ax, base, reach, dim, f"{robot.name}: {values}")
    return fig


def sample_workspace(robot, n=2000, seed=0, progress=None):
    """(n, d) tool points of ``n`` configurations drawn uniformly within the limits."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise SolverInputError(f"samples: expected a positive integer, found {n!r}")
    rng = np.random.default_rng(seed)
    first = _points(robot, robot.random_q(rng))
    out = np.empty((n, first.shape[1]))
    out[0] = first[-1]
    step = max(n // 100, 1)
    for i in range(1, n):
        if progress is not None and i % step == 0:
            progress(i, n, "")
        out[i] = robot.points(robot.random_q(rng))[-1]
    if progress is not None:
        progress(n, n, "")
    return out


def workspace_figure(robot, n=2000, seed=0, progress=None):
    """Tool positions of ``n`` random configurations within the limits (reproducible by
    ``seed``): x-y for planar arms; x-y, x-z and y-z projections for spatial ones."""
    tool = sample_workspace(robot, n, seed, progress)
    base = _points(robot, robot.random_q(np.random.default_rng(seed)))[0]
    dim = tool.shape[1]
    reach = 1.05 * max(_reach(robot), float(np.linalg.norm(tool - base, axis=1).max()))
    pairs = [(0, 1)] if dim == 2 else [(0, 1), (0, 2), (1, 2)]
    fig = _figure((6, 6) if dim == 2 else (15, 5.6))
    names = "xyz"
    size = 4 if n <= 5000 else 1
    for k, (a, b) in enumerate(pairs):
        ax = fig.add_subplot(1, len(pairs), k + 1)
        ax.scatter(tool[:, a], tool[:, b], s=size, color=ARM, alpha=0.35, lw=0, label="tool")
        ax.plot([base[a]], [base[b]], "s", color=BASE, ms=10, label="base")
        ax.set_xlim(base[a] - reach, base[a] + reach)
        ax.set_ylim(base[b] - reach, base[b] + reach)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(names[a])
        ax.set_ylabel(names[b])
        ax.grid(True)
        ax.set_title(f"{names[a]}-{names[b]}" if dim == 3 else f"{robot.name}: workspace", fontsize=10)
    fig.suptitle(f"{robot.name}: tool positions of {n} random configurations (seed {seed})", fontsize=11)
    return fig


def animate(result, robot, target, path, fps=2, dpi=80):
    """Write a GIF of the run: frame i shows iterates 0..i (the lecture's ``hold on`` and
    ``pause``), so there is one frame per row of ``result.history``. -> path"""
    path = check_path(path, gif=True)
    hist, errors = _history(result)
    try:
        from matplotlib.animation import PillowWriter
        import PIL  # noqa: F401
    except ImportError:
        raise IkgenError(MISSING) from None
    all_pts, dim, base, target_p, reach = _scene(robot, hist, target)
    fig = _figure((5, 5))
    ax = _arm_axes(fig, fig.add_gridspec(1, 1)[0, 0], dim)
    writer = PillowWriter(fps=fps)
    try:
        with writer.saving(fig, path, dpi):
            for i in range(len(all_pts)):
                ax.cla()
                _draw_iterates(ax, all_pts, upto=i)
                _draw_markers(ax, base, target_p)
                _frame_axes(ax, base, reach, dim,
                            f"{robot.name}: iterate {i}/{len(all_pts) - 1}, error {errors[i]:.2g}")
                writer.grab_frame()
    except OSError as exc:
        raise IkgenError(f"{path}: cannot write: {exc.strerror or exc}") from None
    return path
