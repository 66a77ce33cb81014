"""Smoke simulations with the real pieces (JSBSim / kinematic helicopter, sensors, estimator, pyrender,
tree segmenter, SSA): short and CI-sized. Worlds are written inline so the tests control the geometry:
an open field and a wall 15 m high across the path."""

import json
from pathlib import Path

import pytest
import yaml

from ssa_sim.sim.experiment import experiment_from_dict
from ssa_sim.sim.results import summaries_equal_ignoring_timing
from ssa_sim.sim.run import run_experiment

pytestmark = pytest.mark.slow

WALL_X = 90.0
SHIPPED_OPEN_FIELD = Path(__file__).resolve().parents[2] / "worlds" / "open_field.yaml"


@pytest.fixture(scope="module")
def worlds(tmp_path_factory):
    d = tmp_path_factory.mktemp("worlds")
    ground = {"size_m": 4000, "cell_m": 100}
    (d / "field.yaml").write_text(yaml.safe_dump({"name": "field", "ground": ground}))
    (d / "wall.yaml").write_text(
        yaml.safe_dump(
            {
                "name": "wall",
                "ground": ground,
                "boxes": [
                    {
                        "name": "wall",
                        "x": WALL_X,
                        "y": 0.0,
                        "w": 8.0,
                        "d": 80.0,
                        "height": 18.0,
                        "material": "concrete",
                    }
                ],
            }
        )
    )
    return d


def experiment(
    worlds, world, vehicle="helicopter", condition="with_state", height=10.0, length=400.0, **extra
):
    path = SHIPPED_OPEN_FIELD if world == "open_field" else worlds / f"{world}.yaml"
    data = {
        "name": f"smoke_{world}_{vehicle}_{condition}",
        "defaults": extra.pop("defaults", "paper"),  # these tests pin the paper's thresholds
        "world": str(path),
        "vehicle": vehicle,
        "condition": condition,
        "segmenter": extra.pop("segmenter", "ground_truth"),
        "cruise_speed_mps": 10.0 if vehicle == "helicopter" else 12.0,
        "duration_s": extra.pop("duration_s", 20.0),
        "output": {"plots": extra.pop("plots", False)},
        "mission": {
            "waypoints": [
                {"x_m": 0, "y_m": 0, "height_m": height, "label": "A"},
                {"x_m": length, "y_m": 0, "label": "B"},
            ],
            "settle": vehicle == "helicopter",
            "reach_radius_m": 15,
            **extra.pop("mission", {}),
        },
        **extra,
    }
    return experiment_from_dict(data, "smoke")


def events(out):
    lines = (out / "events.csv").read_text().splitlines()[1:]
    return [ln.split(",") for ln in lines]


def test_open_field_no_climb_and_files(worlds, tmp_path):
    # Armed after 15 s: in the first seconds the attitude estimate is still settling (up to ~1 deg of
    # pitch error, i.e. a 1-2 px band of ground above the projected horizon, which is a centre-bin
    # detection at tau_b = 30 px).
    cfg = experiment(
        worlds,
        "open_field",
        segmenter="bf_tree",
        plots=True,
        duration_s=35.0,
        avoidance_after_s=15.0,
        mission={"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 800, "y_m": 0}]},
    )
    s = run_experiment(cfg, tmp_path / "run", progress=False)
    # Not strictly zero: with the bf_tree the empty horizon already fills a centre bin with 13-27 px
    # (hazy sky near the horizon taken for non-sky, plus ~0.5 deg of pitch error), close to tau_b = 30 px,
    # so an occasional blip of a few frames happens. No real climb: under a second, height kept.
    assert s["crashes"] == 0 and s["climbing_time_s"] <= 1.0
    assert abs(s["height_mean_m"] - 10.0) < 3.0 and s["height_max_m"] < 13.0
    names = {p.name for p in (tmp_path / "run").iterdir()}
    assert {"config.yaml", "trajectory.csv", "events.csv", "summary.json", "track.png", "height.png"} <= names
    assert json.loads((tmp_path / "run" / "summary.json").read_text()) == s
    rows = (tmp_path / "run" / "trajectory.csv").read_text().splitlines()
    assert len(rows) - 1 >= 10 * 35  # >= 10 Hz


def test_wall_climb_helicopter_with_state(worlds, tmp_path):
    s = run_experiment(experiment(worlds, "wall"), tmp_path / "run", progress=False)
    assert s["climbs"] >= 1 and s["crashes"] == 0
    assert s["height_max_m"] > 18.0


def test_wall_crash_without_avoidance(worlds, tmp_path):
    cfg = experiment(worlds, "wall", avoidance=False, duration_s=14.0)
    s = run_experiment(cfg, tmp_path / "run", progress=False)
    assert s["crashes"] >= 1 and s["crash_obstacles"][0] == "wall" and s["climbs"] == 0
    crash = [e for e in events(tmp_path / "run") if e[1] == "crash"][0]
    assert WALL_X - 10 < float(crash[2]) < WALL_X


def test_no_climb_at_250m(worlds, tmp_path):
    cfg = experiment(worlds, "wall", height=250.0, duration_s=12.0)
    s = run_experiment(cfg, tmp_path / "run", progress=False)
    assert s["climbs"] == 0 and s["crashes"] == 0
    assert abs(s["height_mean_m"] - 250.0) < 2.0


def test_helicopter_no_state_open_field(worlds, tmp_path):
    s = run_experiment(
        experiment(worlds, "field", condition="no_state", duration_s=12.0), tmp_path / "r", progress=False
    )
    assert s["crashes"] == 0 and s["condition"] == "no_state"


def test_fixed_wing_no_state_wall(worlds, tmp_path):
    cfg = experiment(worlds, "wall", vehicle="fixed_wing", condition="no_state", height=10.0, duration_s=12.0)
    s = run_experiment(cfg, tmp_path / "run", progress=False)
    traj = (tmp_path / "run" / "trajectory.csv").read_text().splitlines()
    head = traj[0].split(",")
    adc = [r.split(",")[head.index("adc_s_b")] for r in traj[1:]]
    assert any(a not in ("", "0") for a in adc)  # the camera side sent the wall over the ADC link
    assert s["vehicle"] == "fixed_wing"


def test_same_seed_same_result(worlds, tmp_path):
    cfg = experiment(worlds, "wall", condition="no_state", duration_s=6.0, seed=4)
    a = run_experiment(cfg, tmp_path / "a", progress=False)
    b = run_experiment(cfg, tmp_path / "b", progress=False)
    assert summaries_equal_ignoring_timing(a, b)
    assert (tmp_path / "a" / "trajectory.csv").read_bytes() == (
        tmp_path / "b" / "trajectory.csv"
    ).read_bytes()
    assert (tmp_path / "a" / "events.csv").read_bytes() == (tmp_path / "b" / "events.csv").read_bytes()
    run_experiment(cfg.model_copy(update={"seed": 5}), tmp_path / "c", progress=False)
    assert (tmp_path / "c" / "trajectory.csv").read_bytes() != (
        tmp_path / "a" / "trajectory.csv"
    ).read_bytes()
