import math

import numpy as np
import pytest

from ssa_sim.config import parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.config import default_centre_bins
from ssa_sim.perception.detector import Detector, SsaPerception
from ssa_sim.policies.config import SsaConfig
from ssa_sim.render.camera import CameraModel

CAM = CameraModel()
H, W = CAM.height, CAM.width
BINNER = HorizonBinner(CAM, 10, "body")


def mask_with_columns(cols, top_row=0):
    """Sky mask with obstacle columns `cols` from `top_row` down."""
    sky = np.ones((H, W), bool)
    for c in cols:
        sky[top_row:, c] = False
    return sky


def test_low_pass_step_response():
    cfg = SsaConfig(filter_tau_s=0.5, tau_all_px=1e6, tau_b_px=1e6)
    det = Detector(cfg)
    meas = BINNER.measure(mask_with_columns([70]))  # 60 px in bin 4
    dt = 1.0 / 30.0
    values = [det.update(meas, dt).bins[4] for _ in range(60)]
    t = dt * np.arange(1, 61)
    np.testing.assert_allclose(values, 60.0 * (1.0 - np.exp(-t / 0.5)), rtol=1e-12)
    assert values[14] == pytest.approx(60.0 * (1 - math.exp(-1.0)))  # one time constant: 63.2 %
    d = det.update(meas, dt)
    assert d.bins_raw[4] == 60 and d.s_all_raw == 60 and d.s_all < 60
    det.reset()
    assert det.update(BINNER.measure(mask_with_columns([])), dt).s_all == 0


def test_rise_time_constant_is_used_only_while_a_bin_rises():
    """filter_rise_tau_s: the step up follows the rise constant, the step down the (slower) fall one."""
    cfg = SsaConfig(filter_tau_s=1.0, filter_rise_tau_s=0.1, tau_all_px=1e6, tau_b_px=1e6)
    det, dt = Detector(cfg), 1.0 / 30.0
    on, off = BINNER.measure(mask_with_columns([70])), BINNER.measure(mask_with_columns([]))
    up = [det.update(on, dt).bins[4] for _ in range(30)]
    t = dt * np.arange(1, 31)
    np.testing.assert_allclose(up, 60.0 * (1.0 - np.exp(-t / 0.1)), rtol=1e-12)
    start = up[-1]
    down = [det.update(off, dt).bins[4] for _ in range(30)]
    np.testing.assert_allclose(down, start * np.exp(-t / 1.0), rtol=1e-12)
    sym = Detector(SsaConfig(filter_tau_s=1.0, tau_all_px=1e6, tau_b_px=1e6))
    assert sym.update(on, dt).bins[4] == pytest.approx(60.0 * (1 - math.exp(-dt / 1.0)))


def test_zero_time_constant_means_no_filtering():
    det = Detector(SsaConfig(filter_tau_s=0.0))
    d = det.update(BINNER.measure(mask_with_columns([70])), 1 / 30)
    assert d.bins[4] == 60 and d.s_all == 60
    with pytest.raises(ValueError):
        det.update(BINNER.measure(mask_with_columns([70])), -1.0)


def test_thresholds_s_all_and_centre_bins():
    cfg = SsaConfig(filter_tau_s=0.0, tau_all_px=500.0, tau_b_px=100.0)
    det = Detector(cfg)
    # 2 columns in centre bin 5 = 120 px > tau_b
    d = det.update(BINNER.measure(mask_with_columns([81, 82])), 0.1)
    assert d.above_centre and not d.above_all and d.above_threshold and d.s_b_max == 120
    # the same mass in a side bin (bin 0) does not count as a centre-bin detection
    d = det.update(BINNER.measure(mask_with_columns([1, 2])), 0.1)
    assert not d.above_threshold and d.s_b_max == 0 and d.s_b_max_any == 120
    # spread over many side bins: S_all triggers
    cols = [0, 1, 16, 17, 32, 33, 112, 113, 128, 129]  # 10 columns x 60 px = 600 > 500, none central
    d = det.update(BINNER.measure(mask_with_columns(cols)), 0.1)
    assert d.above_all and not d.above_centre and d.s_all == 600


def test_centre_bins_default_and_configurable():
    assert default_centre_bins(10) == (4, 5)
    assert default_centre_bins(11) == (4, 5, 6)
    assert default_centre_bins(1) == (0,)
    cfg = SsaConfig(filter_tau_s=0.0, tau_b_px=50, centre_bins=(0,))
    binner = HorizonBinner.from_config(CAM, cfg)
    d = Detector(cfg).update(binner.measure(mask_with_columns([1])), 0.1)
    assert d.above_centre and d.theta_r_centre_rad is not None
    with pytest.raises(ValueError, match="centre bins"):  # a binner with other centre bins
        Detector(cfg).update(BINNER.measure(mask_with_columns([1])), 0.1)


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="exp.yaml: ssa.*centre_bins"):
        parse_model(SsaConfig, {"centre_bins": [3, 12]}, "exp.yaml", prefix="ssa")
    with pytest.raises(ConfigError, match="fixed_wing.raise_mode"):
        parse_model(SsaConfig, {"fixed_wing": {"raise_mode": "teleport"}}, "exp.yaml")
    with pytest.raises(ConfigError, match="unknown key"):
        parse_model(SsaConfig, {"tau_everything": 3}, "exp.yaml")
    with pytest.raises(ConfigError, match="n_bins"):
        parse_model(SsaConfig, {"n_bins": 0}, "exp.yaml")
    cfg = parse_model(SsaConfig, {"n_bins": 12, "no_state_gate_deg": 5}, "exp.yaml")
    assert cfg.centre_bins_resolved == (5, 6) and cfg.no_state_gate_rad == pytest.approx(math.radians(5))


def test_uncertain_fraction_over_the_triggering_mass():
    cfg = SsaConfig(filter_tau_s=0.0, tau_all_px=1e6, tau_b_px=50.0)
    unc = np.zeros((H, W), np.float32)
    unc[:, 80] = 0.5  # the centre-bin obstacle is very uncertain
    unc[:, 0] = 0.0
    sky = mask_with_columns([80, 0])
    d = Detector(cfg).update(BINNER.measure(sky, unc), 0.1)
    assert d.above_centre and d.uncertain_fraction == pytest.approx(0.5)
    assert d.uncertainty_sum == pytest.approx(0.5 * 60)  # only rows above the horizon
    # both rules fire: a certain centre detection is not spoilt by uncertain mass at the sides
    both = SsaConfig(filter_tau_s=0.0, tau_all_px=200.0, tau_b_px=50.0)
    unc2 = np.zeros((H, W), np.float32)
    unc2[:, :40] = 0.5
    d = Detector(both).update(BINNER.measure(mask_with_columns([80, *range(10)]), unc2), 0.1)
    assert d.above_all and d.above_centre and d.uncertain_fraction == 0.0
    # clear frame: fraction over all obstacle mass (none) is 0
    d = Detector(cfg).update(BINNER.measure(np.ones((H, W), bool), unc), 0.1)
    assert d.uncertain_fraction == 0.0 and d.uncertainty_sum == pytest.approx(30.0)


def test_perception_uses_level_horizon_without_state():
    sky = np.ones((H, W), bool)
    sky[65:, :] = False  # ground just below the level horizon
    pitch_up = math.radians(10.0)  # the true horizon is lower: the ground rows 65..73 lie above it
    with_state = SsaPerception(CAM, SsaConfig(filter_tau_s=0.0, use_state=True))
    no_state = SsaPerception(CAM, SsaConfig(filter_tau_s=0.0, use_state=False))
    assert with_state.process(sky, None, 0.0, pitch_up, 0.1).s_all > 0
    assert no_state.process(sky, None, 0.0, pitch_up, 0.1).s_all == 0
    d = no_state.process(sky, None, 0.0, pitch_up, 0.1)
    assert d.horizon.v_at(CAM.cx) == pytest.approx(CAM.cy) and d.theta_r_rad is None
