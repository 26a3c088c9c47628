"""Pictures: files are written and show what they must (pixel checks at data -> pixel positions),
the GIF has one frame per iterate, the CLI writes them, and a missing matplotlib is one line."""
from __future__ import annotations

import io
import math
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from PIL import Image, ImageSequence  # noqa: E402  (pillow comes with matplotlib)

import ikgen  # noqa: E402
from ikgen import plot  # noqa: E402
from ikgen.cli import main  # noqa: E402
from ikgen.progress import Progress  # noqa: E402
from tests.helpers import assert_one_line_error, run_cli  # noqa: E402

TARGET = [1.0, 1.0]
Q0 = [math.pi / 3, math.pi / 3]


@pytest.fixture(scope="module")
def arm():
    return ikgen.load("generated/planar2r.py")


@pytest.fixture(scope="module")
def run(arm):
    return arm.ik(TARGET, q0=Q0, method="newton", tol=1e-5, history=True)


@pytest.fixture(scope="module")
def ur5():
    return ikgen.load("generated/ur5.py")


def _png(fig, path):
    plot.save(fig, path)
    img = Image.open(path)
    img.verify()  # a valid PNG
    img = Image.open(path)
    assert img.format == "PNG"
    w, h = fig.get_size_inches() * fig.dpi
    assert img.size == (round(w), round(h))  # pixels = display units: transforms below apply
    assert 200 <= img.size[0] <= 3000 and 200 <= img.size[1] <= 3000
    return np.asarray(img.convert("RGB")).astype(int)


def _pixel(img, ax, xy):
    """(row, col) of the data point xy in the saved image (display y runs upwards)."""
    x, y = ax.transData.transform(np.asarray(xy, dtype=float))
    return img.shape[0] - y, x


def _pixel3d(img, ax, xyz):
    from mpl_toolkits.mplot3d import proj3d

    x2, y2, _ = proj3d.proj_transform(*xyz, ax.get_proj())
    return _pixel(img, ax, (x2, y2))


def _red(img):
    return (img[..., 0] > 200) & (img[..., 1] < 80) & (img[..., 2] < 80)


def _window(mask, rc, half):
    r, c = int(round(rc[0])), int(round(rc[1]))
    return mask[max(r - half, 0):r + half + 1, max(c - half, 0):c + half + 1]


def _outside_legend(mask, ax):
    legend = ax.get_legend()
    if legend is not None:  # the legend shows a star too
        (x0, y0), (x1, y1) = legend.get_window_extent().get_points()
        h = mask.shape[0]
        mask = mask.copy()
        mask[max(int(h - y1) - 1, 0):int(h - y0) + 2, max(int(x0) - 1, 0):int(x1) + 2] = False
    return mask


def _assert_red_star_at(img, ax, rc, tol=4.0):
    red = _outside_legend(_red(img), ax)
    rows, cols = np.nonzero(red)
    assert rows.size > 30, "no red target marker"
    # every red pixel (but the legend's) belongs to the star: their centre is the target
    assert abs(rows.mean() - rc[0]) < tol and abs(cols.mean() - rc[1]) < tol, (rows.mean(), cols.mean(), rc)
    assert rows.max() - rows.min() < 40 and cols.max() - cols.min() < 40


def _fk2r(q):
    """The lecture's chain, written here: base, elbow, tip."""
    t1, t2 = q
    elbow = np.array([math.cos(t1), math.sin(t1)])
    return np.array([[0.0, 0.0], elbow, elbow + [math.cos(t1 + t2), math.sin(t1 + t2)]])


def test_solve_figure_shows_target_base_and_every_iterate(arm, run, tmp_path):
    fig = plot.solve_figure(run, arm, TARGET)
    img = _png(fig, tmp_path / "solve.png")
    ax, err_ax = fig.axes[0], fig.axes[1]
    # the lecture's frame: equal axes at +-(a1 + a2) (a little margin), grid on
    lo, hi = ax.get_xlim()
    assert 2.0 <= hi <= 2.2 and -2.2 <= lo <= -2.0 and ax.get_ylim() == (lo, hi)
    assert ax.xaxis.get_gridlines()[0].get_visible()

    _assert_red_star_at(img, ax, _pixel(img, ax, TARGET))
    dark = img.max(axis=2) < 50
    assert _window(dark, _pixel(img, ax, (0, 0)), 4).mean() > 0.9, "no black square at the base"

    # one arm per iterate; the last one is result.q, checked against FK written in this test
    arms = [ln for ln in ax.get_lines() if ln.get_color() == plot.ARM]
    assert len(arms) == len(run.history)
    np.testing.assert_allclose(np.c_[arms[-1].get_xdata(), arms[-1].get_ydata()], _fk2r(run.q), atol=1e-12)
    np.testing.assert_allclose(np.c_[arms[0].get_xdata(), arms[0].get_ydata()], _fk2r(Q0), atol=1e-12)
    assert arms[0].get_alpha() < 0.5 < arms[-1].get_alpha() == 1.0
    # bold blue at the final elbow, faded (light) blue at the first elbow
    blue = (img[..., 2] > 200) & (img[..., 0] < 60) & (img[..., 1] < 60)
    assert _window(blue, _pixel(img, ax, _fk2r(run.q)[1]), 2).any()
    r, g, b = (img[..., i] for i in range(3))
    faded = (b > 235) & (r > 150) & (r < 240) & (abs(r - g) < 12)
    assert _window(faded, _pixel(img, ax, _fk2r(Q0)[1]), 3).any()

    # error panel: log scale, the run's errors, which are |FK(q_k) - target|_inf recomputed here
    assert err_ax.get_yscale() == "log"
    ydata = err_ax.get_lines()[0].get_ydata()
    np.testing.assert_allclose(ydata, run.history_error)
    independent = [np.abs(_fk2r(q)[-1] - TARGET).max() for q in run.history]
    np.testing.assert_allclose(ydata, independent, rtol=1e-9, atol=1e-14)


def test_error_figure_floors_zero_errors(run, tmp_path):
    class Fake:
        status, iterations, history = "converged", 2, np.zeros((3, 2))
        history_error = np.array([1.0, 1e-3, 0.0])

    fig = plot.error_figure(Fake())
    _png(fig, tmp_path / "err.png")
    y = fig.axes[0].get_lines()[0].get_ydata()
    assert fig.axes[0].get_yscale() == "log" and y[2] > 0 and y[2] <= 1e-16
    _png(plot.error_figure(run, tol=1e-5), tmp_path / "err2.png")


def test_no_history_is_a_one_line_error(arm):
    bare = arm.ik(TARGET, q0=Q0, method="newton")
    with pytest.raises(ikgen.IkgenError, match="history=True"):
        plot.solve_figure(bare, arm, TARGET)


def test_spatial_solve_is_3d_with_target_at_pose_position(ur5, tmp_path):
    pose = ur5.fk(np.array([0.4, -1.1, 1.3, -0.6, 1.2, 0.3]))
    res = ur5.ik(pose, q0=[-1.0, -0.5, 0.5, 0.0, 0.5, 0.0], method="dls", history=True)
    fig = plot.solve_figure(res, ur5, pose, error_panel=False)
    img = _png(fig, tmp_path / "ur5.png")
    ax = fig.axes[0]
    assert ax.name == "3d" and len(fig.axes) == 1
    _assert_red_star_at(img, ax, _pixel3d(img, ax, pose[:3, 3]), tol=5.0)
    dark = img.max(axis=2) < 50
    assert _window(dark, _pixel3d(img, ax, (0, 0, 0)), 4).mean() > 0.8


def test_configuration_figure(arm, ur5, tmp_path):
    q = [0.3, 0.9]
    fig = plot.configuration_figure(arm, q, target=TARGET)
    img = _png(fig, tmp_path / "q.png")
    ax = fig.axes[0]
    _assert_red_star_at(img, ax, _pixel(img, ax, TARGET))
    line = [ln for ln in ax.get_lines() if ln.get_color() == plot.ARM]
    assert len(line) == 1
    np.testing.assert_allclose(np.c_[line[0].get_xdata(), line[0].get_ydata()], _fk2r(q), atol=1e-12)
    _png(plot.configuration_figure(ur5, np.zeros(6)), tmp_path / "q3.png")
    assert not _red(_png(plot.configuration_figure(arm, q), tmp_path / "nt.png")).any()  # no target, no star


def test_workspace_figure(arm, ur5, tmp_path):
    fig = plot.workspace_figure(arm, n=400, seed=3)
    _png(fig, tmp_path / "ws.png")
    pts = fig.axes[0].collections[0].get_offsets()
    assert pts.shape == (400, 2)
    r = np.linalg.norm(pts, axis=1)
    assert r.max() <= 2.0 + 1e-12 and r.max() > 1.9 and r.min() < 0.5  # |tip| = 2|cos(theta2/2)| fills the disc
    again = plot.workspace_figure(arm, n=400, seed=3).axes[0].collections[0].get_offsets()
    other = plot.workspace_figure(arm, n=400, seed=4).axes[0].collections[0].get_offsets()
    np.testing.assert_array_equal(pts, again)
    assert not np.allclose(pts, other)
    fig3 = plot.workspace_figure(ur5, n=200, seed=0)
    _png(fig3, tmp_path / "ws3.png")
    assert len(fig3.axes) == 3  # x-y, x-z, y-z
    with pytest.raises(ikgen.IkgenError, match="samples"):
        plot.workspace_figure(arm, n=0)


def test_animation_has_one_frame_per_iterate(arm, run, tmp_path):
    path = plot.animate(run, arm, TARGET, tmp_path / "run.gif")
    with Image.open(path) as gif:
        assert gif.format == "GIF"
        frames = [f.convert("RGB") for f in ImageSequence.Iterator(gif)]
    assert len(frames) == len(run.history) == run.iterations + 1
    assert len({f.size for f in frames}) == 1
    first, last = (np.asarray(f).astype(int) for f in (frames[0], frames[-1]))
    assert _red(first).sum() > 20 and _red(last).sum() > 20  # the target on every frame
    assert np.abs(first - last).sum() > 0
    with pytest.raises(ikgen.IkgenError, match=r"\*\.gif"):
        plot.animate(run, arm, TARGET, tmp_path / "run.png")


def test_save_errors_name_the_file(arm, tmp_path):
    fig = plot.configuration_figure(arm, [0, 0])
    with pytest.raises(ikgen.IkgenError, match=r"fig\.xyz: unsupported image type"):
        plot.save(fig, tmp_path / "fig.xyz")
    with pytest.raises(ikgen.IkgenError, match="does not exist"):
        plot.save(fig, tmp_path / "no" / "fig.png")


# -- missing matplotlib --------------------------------------------------------------------------
def test_missing_matplotlib_is_the_install_hint(arm, run, monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    with pytest.raises(ikgen.IkgenError) as info:
        plot.solve_figure(run, arm, TARGET)
    assert str(info.value) == "matplotlib is needed for plots: pip install 'ikgen[plot]'"
    out = tmp_path / "x.png"
    code = main(["solve", "generated/planar2r.py", "--target", "1", "1", "--plot", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    assert err == "ikgen: error: matplotlib is needed for plots: pip install 'ikgen[plot]'\n"
    for argv in (["plot", "generated/planar2r.py", "--q", "0", "0", "--out", str(out)],
                 ["workspace", "generated/planar2r.py", "--out", str(out)]):
        assert main(argv) == 2
        assert capsys.readouterr().err.count("\n") == 1


# -- CLI -----------------------------------------------------------------------------------------
def test_cli_solve_writes_pictures(tmp_path, capsys):
    png, err, gif = tmp_path / "s.png", tmp_path / "e.png", tmp_path / "s.gif"
    code = main(["solve", "generated/planar2r.py", "--target", "1", "1", "--guess", "1.0472", "1.0472",
                 "--method", "newton", "--tol", "1e-5", "--plot", str(png), "--plot-error", str(err),
                 "--animate", str(gif)])
    out = capsys.readouterr().out
    assert code == 0 and f"wrote {png}" in out
    for p in (png, err):
        with Image.open(p) as im:
            assert im.format == "PNG" and im.size[0] > 300
    with Image.open(gif) as im:
        assert im.n_frames >= 3


def test_cli_solve_json_unchanged_by_plot(tmp_path, capsys):
    import json

    args = ["solve", "generated/planar2r.py", "--target", "1", "1", "--guess", "1.0472", "1.0472", "--json"]
    assert main(args) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(args + ["--plot", str(tmp_path / "j.png")]) == 0
    assert json.loads(capsys.readouterr().out) == plain and (tmp_path / "j.png").exists()


def test_cli_bad_picture_name_fails_before_solving(tmp_path, capsys):
    code = main(["solve", "generated/planar2r.py", "--target", "1", "1", "--animate", str(tmp_path / "a.png")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "*.gif" in err


def test_cli_plot_and_workspace_write_files(tmp_path, capsys):
    q = tmp_path / "q.png"
    assert main(["plot", "generated/planar2r.py", "--q", "0.3", "0.9", "--target", "1", "1", "--out", str(q)]) == 0
    ws = tmp_path / "ws.png"
    assert main(["workspace", "generated/ur5.py", "--out", str(ws), "--samples", "300", "--seed", "2"]) == 0
    for p in (q, ws):
        with Image.open(p) as im:
            assert im.format == "PNG"
    captured = capsys.readouterr()
    assert captured.err == ""  # not a TTY: no progress bar
    assert main(["plot", "generated/planar2r.py", "--q", "0.3", "--out", str(q)]) == 2
    assert "--q: robot 'planar2r' has 2 joints" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["build", "solve", "check", "plot", "workspace"])
def test_every_subcommand_help_has_an_example(command, capsys):
    assert main([command, "--help"]) == 0
    assert f"ikgen {command}" in capsys.readouterr().out.split("example")[-1]


# -- progress ------------------------------------------------------------------------------------
class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_only_on_a_tty():
    tty, pipe = _Tty(), io.StringIO()
    for stream in (tty, pipe):
        with Progress("build", stream=stream) as p:
            p(1, 4, "robots/ur5.yaml")
    assert pipe.getvalue() == ""
    text = tty.getvalue()
    assert "build [" in text and "1/4 robots/ur5.yaml" in text and text.endswith("\r")
    quiet = _Tty()
    Progress("x", stream=quiet, enabled=False)(1, 2)
    assert quiet.getvalue() == ""


def test_build_reports_progress_per_file(tmp_path, monkeypatch, capsys):
    calls = []
    ikgen.build(["robots/planar2r.yaml", "robots/ur5.yaml"], out_dir=str(tmp_path),
                progress=lambda i, n, path: calls.append((i, n, path)))
    stages = ["parsing", "deriving FK and Jacobian (sympy)", "CSE and printing kernels"]
    assert calls == [(i, 2, f"{path}: {stage}") for i, path in enumerate(["robots/planar2r.yaml", "robots/ur5.yaml"])
                     for stage in stages]
    tty = _Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    assert main(["build", "robots/planar2r.yaml", "robots/ur5.yaml", "--out", str(tmp_path)]) == 0
    assert "build [" in tty.getvalue() and "robots/ur5.yaml" in tty.getvalue()
    tty2 = _Tty()
    monkeypatch.setattr(sys, "stderr", tty2)
    assert main(["build", "robots/planar2r.yaml", "robots/ur5.yaml", "--out", str(tmp_path), "--quiet"]) == 0
    assert tty2.getvalue() == ""


NO_POINTS_YAML = """name: nopoints
joints: [a, b]
fk:
  x: cos(a) + cos(a + b)
  y: sin(a) + sin(a + b)
"""


@pytest.mark.parametrize("command", [["plot", "--q", "0.1", "0.2", "--out", "arm.png"],
                                     ["workspace", "--out", "ws.png", "--samples", "10"],
                                     pytest.param(["solve", "--target", "1", "1", "--plot", "solve.png"],
                                                  marks=pytest.mark.slow)])  # solves (compiles) first
def test_a_robot_without_points_says_what_is_missing(tmp_path, command):
    (tmp_path / "nopoints.yaml").write_text(NO_POINTS_YAML)
    proc = run_cli(command[0], "nopoints.yaml", *command[1:], cwd=tmp_path)
    line = assert_one_line_error(proc)
    assert "has no points to draw; add a points: section" in line
    assert not list(tmp_path.glob("*.png"))
