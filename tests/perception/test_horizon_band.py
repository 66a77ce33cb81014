"""The horizon band (`ssa.horizon_band_deg`): pixels whose ray rises less than the band above the
projected horizon count neither as obstacle nor as above the horizon; 0 is the paper's binner."""

import math
from pathlib import Path

import numpy as np
import pytest

from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.config import PerceptionConfig
from ssa_sim.render.camera import CameraModel
from ssa_sim.sim.experiment import experiment_from_dict, load_experiment
from ssa_sim.sim.run import run_experiment

OPEN_FIELD = Path(__file__).resolve().parents[2] / "experiments" / "defaults_only" / "open_field.yaml"
CAM = CameraModel()
H, W = CAM.height, CAM.width


def elevation_deg(roll, pitch):
    """(H, W) elevation of every pixel ray above the horizon of (roll, pitch), from the binner's horizon."""
    hz = HorizonBinner(CAM).horizon(roll, pitch)
    uu, vv = np.meshgrid(np.arange(W, dtype=float), np.arange(H, dtype=float))
    rays = np.stack([(uu - CAM.cx) / CAM.fx, (vv - CAM.cy) / CAM.fy, np.ones_like(uu)], axis=-1)
    s = rays @ hz.up_cam / np.linalg.norm(rays, axis=-1)
    return np.degrees(np.arcsin(s))


def test_rows_at_the_horizon_are_not_obstacle():
    # Level camera: the horizon runs through v = cy = 59.5; in the centre bins rows 59, 58, 57 lie 0.36,
    # 1.07, 1.77 deg above it. Off the axis a row rises less (the band is an angle: wider there in px).
    sky = np.ones((H, W), bool)
    sky[57:60] = False  # the segmenter's non-sky rows at the horizon
    paper = HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, 0.0)
    band = HorizonBinner(CAM, 10, "earth", horizon_band_rad=math.radians(1.5)).measure(sky, None, 0.0, 0.0)
    assert np.all(paper.counts == 3 * 16) and np.all(band.counts[4:6] == 16)  # only row 57 is above it
    assert band.counts[0] == 0 and band.counts[9] == 0
    assert band.theta_r_rad == pytest.approx(paper.theta_r_rad)  # the highest pixel is still row 57


def test_obstacle_above_the_band_counts_in_full():
    sky = np.ones((H, W), bool)
    sky[30:60, 72:88] = False  # a post in the centre bins, 30 rows up from the horizon
    paper = HorizonBinner(CAM).measure(sky, None, 0.0, 0.0)
    band = HorizonBinner(CAM, horizon_band_rad=math.radians(1.5)).measure(sky, None, 0.0, 0.0)
    assert paper.counts.sum() == 30 * 16 and band.counts.sum() == 28 * 16


@pytest.mark.parametrize("roll_deg,pitch_deg", [(0.0, 0.0), (12.0, -4.0), (-25.0, 8.0)])
def test_band_is_an_elevation_threshold(roll_deg, pitch_deg):
    r, p = math.radians(roll_deg), math.radians(pitch_deg)
    b = HorizonBinner(CAM, 10, "body", horizon_band_rad=math.radians(2.0))
    el = elevation_deg(r, p)
    assert b.capacity(r, p).sum() == np.count_nonzero(el > 2.0)
    m = b.measure(np.zeros((H, W), bool), np.ones((H, W)), r, p)
    assert m.uncertainty_sum == np.count_nonzero(el > 2.0)  # the band is not "above the horizon" either


def test_zero_band_is_the_paper_binner():
    rng = np.random.default_rng(3)
    sky = rng.random((H, W)) > 0.3
    unc = rng.random((H, W))
    for mode in ("earth", "body"):
        a = HorizonBinner(CAM, 10, mode).measure(sky, unc, 0.1, -0.05)
        b = HorizonBinner.from_config(CAM, PerceptionConfig(bin_mode=mode)).measure(sky, unc, 0.1, -0.05)
        assert np.array_equal(a.counts, b.counts) and a.uncertainty_sum == b.uncertainty_sum
    assert PerceptionConfig().horizon_band_deg == 0.0


def test_band_is_a_flown_value_of_the_helicopter_only():
    def ssa(vehicle, defaults="flown"):
        data = {"name": "t", "world": "worlds/open_field.yaml", "vehicle": vehicle, "defaults": defaults,
                "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 300, "y_m": 0}]}}  # fmt: skip
        return experiment_from_dict(data, "t").ssa

    assert ssa("helicopter").horizon_band_deg > 0.0
    assert ssa("helicopter", "paper").horizon_band_deg == 0.0
    assert ssa("fixed_wing").horizon_band_deg == 0.0


def test_band_out_of_range_is_refused():
    with pytest.raises(ValueError):
        HorizonBinner(CAM, horizon_band_rad=-0.01)


@pytest.mark.slow
def test_default_only_helicopter_does_not_climb_over_the_open_field(tmp_path):
    # Without the band it climbs at 0.1 s (seed 1): the estimate's attitude sigma is still ~1 deg and a
    # row of open ground stands above the projected horizon (120 s: 7 climbs, 10 -> 51 m).
    runs = {}
    for band, sets in (("flown", []), ("none", ["ssa.horizon_band_deg=0", "ssa.horizon_band_sigmas=0"])):
        cfg = load_experiment(OPEN_FIELD, ["seed=1", "duration_s=4", "output.plots=false", *sets])
        runs[band] = run_experiment(cfg, tmp_path / band, progress=False)
    assert runs["none"]["climbs"] >= 1
    assert runs["flown"]["climbs"] == 0 and runs["flown"]["climbing_time_s"] == 0.0
