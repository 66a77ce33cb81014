"""Run plots: print resolution, pdf / svg beside the PNG with the same bytes for the same run, the top
view framed on the flight, and the --figures / output.figures plumbing."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yaml
from PIL import Image

from ssa_sim.sim import plots
from ssa_sim.sim.experiment import config_hash, experiment_from_dict, experiment_to_dict

ALL = ("png", "pdf", "svg")


def traj(n=60, x_end=100.0):
    t = np.linspace(0.0, 6.0, n)
    z = 10.0 + 3.0 * np.sin(t)
    return {"time_s": t, "x_m": np.linspace(0.0, x_end, n), "y_m": np.zeros(n), "z_m": z, "est_z_m": z + 0.1,
            "height_ref_m": np.full(n, 10.0), "obstacle_top_m": np.full(n, 5.0), "sig": t * 3.0}  # fmt: skip


FOOT = [(np.array([[20, -5], [30, -5], [30, 5], [20, 5]], float), 8.0)]


def write_all(folder, formats=ALL):
    tr = traj()
    wps = np.array([[0.0, 0.0], [100.0, 0.0]])
    kw = {"title": "t"} if formats is None else {"title": "t", "formats": formats}
    plots.plot_track(
        folder / "track.png", tr, FOOT, np.array([[50.0, 0.0]]), wps, np.array([True, False]), **kw
    )
    plots.plot_height(folder / "height.png", tr, np.array([3.0]), **kw)
    plots.plot_signal(folder / "signal.png", tr, 10.0, "sig", **kw)


def test_png_at_200_dpi_or_more(tmp_path):
    write_all(tmp_path, formats=None)  # the default: PNG only
    for name in ("track.png", "height.png", "signal.png"):
        with Image.open(tmp_path / name) as im:
            assert min(im.info["dpi"]) >= 199.5, (name, im.info.get("dpi"))
            assert im.width >= 1200  # a 6 in wide figure or more, at 200 dpi
    assert sorted(p.name for p in tmp_path.iterdir()) == ["height.png", "signal.png", "track.png"]


def test_pdf_and_svg_beside_the_png_same_bytes_twice(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()
    write_all(a)
    write_all(b)
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(f"{s}.{f}" for s in ("track", "height", "signal") for f in ALL)
    for name in names:
        data = (a / name).read_bytes()
        assert data == (b / name).read_bytes(), f"{name} differs between two identical runs"
        assert b"CreationDate" not in data and b"<dc:date>" not in data and b"Matplotlib v" not in data
    assert (a / "track.pdf").read_bytes()[:5] == b"%PDF-" and b"<svg" in (a / "track.svg").read_bytes()[:1000]


@pytest.fixture
def captured(monkeypatch):
    """The figures the plots save (kept open), instead of writing them."""
    figs = []
    monkeypatch.setattr(plots, "save_figure", lambda fig, path, formats=("png",): figs.append(fig) or [path],
                        raising=False)  # fmt: skip
    return figs


def _limits(fig):
    ax = fig.axes[0]
    return (*ax.get_xlim(), *ax.get_ylim())


def test_track_is_framed_on_the_flight_not_the_mission(tmp_path, captured):
    """A 100 m track of a 3 km mission: the window is the track and a margin; a waypoint 40 m off the
    track is in it, the far ones are not."""
    wps = np.array([[0.0, 0.0], [140.0, 0.0], [3000.0, 0.0], [3000.0, 2000.0]])
    plots.plot_track(tmp_path / "track.png", traj(x_end=100.0), FOOT, None, wps, None)
    assert len(captured) == 1
    x0, x1, y0, y1 = _limits(captured[0])
    assert -45.0 <= x0 <= -10.0 and 150.0 <= x1 <= 200.0, (x0, x1)  # the near waypoint at 140 m
    assert y1 - y0 < 0.6 * (x1 - x0) and y0 < -20.0 and y1 > 20.0  # a straight path keeps some height


def test_track_window_of_a_long_flight_holds_it_all(tmp_path, captured):
    tr = traj(x_end=2000.0)
    tr["y_m"] = np.linspace(0.0, 500.0, len(tr["x_m"]))
    plots.plot_track(tmp_path / "track.png", tr, FOOT, None, np.array([[0.0, 0.0], [2000.0, 500.0]]), None)
    x0, x1, y0, y1 = _limits(captured[0])
    assert x0 < 0.0 and x1 > 2000.0 and y0 < 0.0 and y1 > 500.0 and x1 - x0 < 2100.0


def _cfg(tmp_path, **output):
    world = tmp_path / "w.yaml"
    world.write_text("name: w\n")
    data = {"name": "r", "world": str(world), "vehicle": "helicopter",
            "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 100, "y_m": 0}]}}  # fmt: skip
    if output:
        data["output"] = output
    return experiment_from_dict(data, "test"), data


def test_output_figures_default_keeps_the_config_hash(tmp_path):
    cfg, _ = _cfg(tmp_path)
    assert cfg.output.figures == ("png",)
    assert "figures" not in experiment_to_dict(cfg)["output"]  # runs of before keep their hash (resume)
    pdf, _ = _cfg(tmp_path, figures=["pdf"])
    assert pdf.output.figures == ("png", "pdf")
    assert experiment_to_dict(pdf)["output"]["figures"] == ["png", "pdf"]
    assert config_hash(pdf) != config_hash(cfg)
    yaml.safe_dump(pdf.model_dump())  # YAML-safe as the sweep's worker writes it


def test_write_run_files_writes_the_configured_formats(tmp_path):
    from test_results_files import fake_recorder, summary_of

    from ssa_sim.sim.results import write_run_files

    cfg, _ = _cfg(tmp_path, figures=["png", "svg"])
    out = tmp_path / "run"
    out.mkdir()
    write_run_files(out, cfg, fake_recorder(), summary_of(cfg, fake_recorder()), footprints=[("b", *FOOT[0])])
    names = {p.name for p in out.iterdir()}
    assert {"track.png", "track.svg", "height.png", "height.svg"} <= names and "track.pdf" not in names


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "ssa_sim", *args], capture_output=True, text=True)


@pytest.mark.parametrize(
    "args,needle",
    [(["--figures", "gif"], "--figures"), (["--figures", ""], "--figures"),
     (["--set", "output.figures=[png, gif]"], "output.figures")],
)  # fmt: skip
def test_bad_figures_exit_2_one_line(tmp_path, args, needle):
    _, data = _cfg(tmp_path)
    exp = tmp_path / "exp.yaml"
    exp.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    r = run_cli("run", str(exp), "--out", str(out), "--no-progress", *args)
    assert r.returncode == 2, r.stderr
    err = [ln for ln in r.stderr.splitlines() if not ln.startswith("INFO")]
    assert len(err) == 1 and needle in err[0] and "Traceback" not in r.stderr, r.stderr
    assert not out.exists()


def test_run_figures_flag_sets_output_figures(tmp_path, monkeypatch):
    import ssa_sim.sim.run as run_mod
    from ssa_sim.cli import main

    _, data = _cfg(tmp_path)
    exp = tmp_path / "exp.yaml"
    exp.write_text(yaml.safe_dump(data))
    seen = {}

    def fake_run(cfg, out, **kw):
        seen["figures"] = cfg.output.figures
        return {"crashes": 0, "height_mean_m": 1.0, "height_std_m": 0.0, "waypoints_reached": 0,
                "waypoints_total": 2, "completed": False, "sim_time_s": 1.0, "rtf": 1.0}  # fmt: skip

    monkeypatch.setattr(run_mod, "run_experiment", fake_run)
    assert main(["run", str(exp), "--out", str(tmp_path / "o"), "--figures", "pdf,svg"]) == 0
    assert seen["figures"] == ("png", "pdf", "svg")
