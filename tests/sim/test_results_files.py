"""The results folder: files, columns, summary keys, plots; deterministic CSV text."""

import json
import math

import numpy as np
import pytest
import yaml

from ssa_sim.policies.base import SSA_TELEMETRY, SignalPlot
from ssa_sim.sim.core import RunResult
from ssa_sim.sim.experiment import experiment_from_dict, load_experiment
from ssa_sim.sim.recorder import Recorder, trajectory_columns
from ssa_sim.sim.results import build_summary, summaries_equal_ignoring_timing, write_run_files

TRAJECTORY_COLUMNS = trajectory_columns([c.name for c in SSA_TELEMETRY])


@pytest.fixture
def cfg(tmp_path):
    world = tmp_path / "w.yaml"
    world.write_text("name: w\n")
    data = {
        "name": "r",
        "world": str(world),
        "vehicle": "helicopter",
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 100, "y_m": 0}]},
    }
    return experiment_from_dict(data, "test")


def fake_recorder(n=50):
    rec = Recorder(TRAJECTORY_COLUMNS)
    for i in range(n):
        t = i * 0.1
        z = 10.0 + (5.0 if 20 <= i < 30 else 0.0)
        row = [math.nan] * len(TRAJECTORY_COLUMNS)
        vals = dict(
            time_s=t,
            x_m=i * 1.0,
            y_m=0.0,
            z_m=z,
            est_z_m=z + 0.1,
            height_ref_m=10.0,
            climbing=1 if 20 <= i < 25 else 0,
            obstacle_top_m=8.0 if 20 <= i < 30 else 0.0,
            adc_s_b=i * 3.0,
        )
        for k, v in vals.items():
            row[TRAJECTORY_COLUMNS.index(k)] = v
        rec.add_row(tuple(row))
    rec.event(2.0, "climb_start", np.array([20.0, 0, 10]), "10.0")
    rec.event(2.5, "climb_stop", np.array([25.0, 0, 15]), "15.0")
    rec.event(3.0, "crash", np.array([30.0, 0, 15]), "tower_1")
    return rec


def summary_of(cfg, rec, wall=1.0):
    res = RunResult(
        rec,
        sim_time_s=5.0,
        wall_time_s=wall,
        waypoints_reached=1,
        waypoints_total=2,
        completed=False,
        stop_reason="time_limit",
        camera_frames=150,
        policy_summary={},
        signal_plot=None,
    )
    return build_summary(cfg, res)


def test_summary_values(cfg):
    rec = fake_recorder()
    s = summary_of(cfg, rec)
    z = np.array([r[TRAJECTORY_COLUMNS.index("z_m")] for r in rec.rows])
    assert s["crashes"] == 1 and s["crash_obstacles"] == ["tower_1"]
    assert s["height_mean_m"] == pytest.approx(z.mean()) and s["height_std_m"] == pytest.approx(z.std())
    assert s["rtf"] == pytest.approx(5.0) and s["climbs"] == 1
    assert s["climbing_time_s"] == pytest.approx(0.5)
    for key in (
        "crashes",
        "height_mean_m",
        "height_std_m",
        "sim_time_s",
        "wall_time_s",
        "rtf",
        "waypoints_reached",
        "completed",
    ):
        assert key in s
    assert summaries_equal_ignoring_timing(s, summary_of(cfg, rec, wall=3.0))
    assert not summaries_equal_ignoring_timing(s, {**s, "crashes": 0})


def test_run_files(cfg, tmp_path):
    rec = fake_recorder()
    out = tmp_path / "run"
    out.mkdir()
    s = summary_of(cfg, rec)
    write_run_files(
        out,
        cfg,
        rec,
        s,
        footprints=[("b", np.array([[20, -5], [30, -5], [30, 5], [20, 5]]), 8.0)],
        signal_plot=SignalPlot("adc_s_b", 32, "camera signal", "counts"),
    )
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "config.yaml",
        "events.csv",
        "height.png",
        "signal.png",
        "summary.json",
        "track.png",
        "trajectory.csv",
    ]
    lines = (out / "trajectory.csv").read_text().splitlines()
    assert lines[0].split(",") == list(TRAJECTORY_COLUMNS) and len(lines) == 51
    ev = (out / "events.csv").read_text().splitlines()
    assert ev[0] == "time_s,kind,x_m,y_m,z_m,detail" and ev[3].startswith("3.000000,crash,30.000000")
    assert json.loads((out / "summary.json").read_text()) == s
    # The written config loads back to the same experiment.
    again = load_experiment(out / "config.yaml")
    assert again == cfg
    for png in ("track.png", "height.png", "signal.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_csv_text_is_deterministic():
    a, b = fake_recorder(), fake_recorder()
    assert a.trajectory_csv() == b.trajectory_csv() and a.events_csv() == b.events_csv()
    assert ",," in a.trajectory_csv()  # NaN -> empty field


def test_plots_off(cfg, tmp_path):
    cfg2 = cfg.model_copy(update={"output": cfg.output.model_copy(update={"plots": False})})
    write_run_files(tmp_path, cfg2, fake_recorder(), summary_of(cfg2, fake_recorder()))
    assert not (tmp_path / "track.png").exists() and (tmp_path / "summary.json").exists()
    yaml.safe_load((tmp_path / "config.yaml").read_text())
