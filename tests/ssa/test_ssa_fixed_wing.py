import logging
import math

import numpy as np
import pytest

from ssa_sim.render.camera import CameraModel
from ssa_sim.ssa.bins import HorizonBinner
from ssa_sim.ssa.config import FixedWingConfig, SsaConfig
from ssa_sim.ssa.detector import SsaPerception
from ssa_sim.ssa.fixed_wing import AdcLink, FixedWingPolicy

CAM = CameraModel()
H, W = CAM.height, CAM.width
DEG = math.radians(1.0)


def test_adc_full_scale_is_the_top_half():
    link = AdcLink.for_binner(FixedWingConfig(), HorizonBinner(CAM, 10, "body"))
    assert link.full_scale_sb_px == 16 * 60 and link.full_scale_all_px == W * H / 2


def test_adc_scaling_quantisation_and_saturation():
    link = AdcLink(FixedWingConfig(), 960.0, 9600.0)
    assert link.volts(480.0, 960.0) == pytest.approx(1.65)
    assert link.encode_values(480.0, 4800.0) == (512, 512)
    assert link.encode_values(0.0, 0.0) == (0, 0)
    assert link.encode_values(960.0, 9600.0) == (1024, 1024)
    assert link.encode_values(1.0, 9.0) == (1, 1)  # round(1024/960) and round(0.96)
    assert link.encode_values(0.4, 4.0) == (0, 0)  # below half a count
    assert link.encode_values(5000.0, -3.0) == (1024, 0)  # saturates at both ends
    a, b = link.encode_values(123.4, 5678.9)
    assert isinstance(a, int) and isinstance(b, int) and 0 <= a <= 1024 and 0 <= b <= 1024
    assert link.counts_to_px(512) == pytest.approx(480.0)
    small = AdcLink(FixedWingConfig(full_scale_sb_px=100.0), 960.0, 9600.0)
    assert small.full_scale_sb_px == 960.0  # explicit full scales win over the config in __init__
    fs = AdcLink.for_binner(FixedWingConfig(full_scale_sb_px=100.0), HorizonBinner(CAM, 10, "body"))
    assert fs.encode_values(200.0, 0.0)[0] == 1024
    with pytest.raises(ValueError):
        link.encode_values(float("nan"), 0.0)


def test_encode_detection_from_the_no_state_camera():
    cfg = SsaConfig(use_state=False, bin_mode="body", filter_tau_s=0.0)
    cam_side = SsaPerception(CAM, cfg)
    link = AdcLink.for_binner(cfg.fixed_wing, cam_side.binner)
    sky = np.ones((H, W), bool)
    sky[:, 0:4] = False  # 4 x 60 = 240 px in bin 0 (a side bin)
    d = cam_side.process(sky, None, 0.3, 0.2, 1 / 30)  # attitude is ignored without state
    assert link.encode(d) == (round(1024 * 240 / 960), round(1024 * 240 / 9600))
    centre = AdcLink.for_binner(FixedWingConfig(sb_source="centre"), cam_side.binner)
    assert centre.encode(d)[0] == 0


def test_waypoint_raise_increment():
    pol = FixedWingPolicy(SsaConfig(fixed_wing=FixedWingConfig(threshold_counts=100)))
    z = 0.0
    for _ in range(4):
        z, raised = pol.update(300, 0, 1 * DEG, -2 * DEG, z, 30.0)
        assert raised
    assert z == pytest.approx(2.0) and pol.raises == 4
    assert pol.update(100, 1024, 0.0, 0.0, z, 30.0) == (2.0, False)  # not above the threshold
    assert pol.update(300, 0, 6 * DEG, 0.0, z, 30.0) == (2.0, False)  # roll outside +-5 deg
    assert pol.update(300, 0, 0.0, -5.5 * DEG, z, 30.0) == (2.0, False)  # pitch outside
    assert pol.update(300, 0, 5 * DEG, 5 * DEG, z, 30.0) == (2.5, True)  # the interval is closed


def test_waypoint_raise_to_aircraft_height():
    pol = FixedWingPolicy(FixedWingConfig(threshold_counts=100, raise_mode="to_aircraft_height"))
    z, raised = pol.update(300, 0, 0.0, 0.0, 0.0, 20.0)  # descending towards 0 m, aircraft at 20 m
    assert raised and z == pytest.approx(20.5)
    z, _ = pol.update(300, 0, 0.0, 0.0, z, 20.2)
    assert z == pytest.approx(21.0)  # keeps rising from the waypoint once it is above the aircraft
    assert pol.update(300, 0, 0.0, 0.0, 40.0, 20.0) == (40.5, True)  # never lowers a higher waypoint


def test_s_all_channel_rule_optional():
    pol = FixedWingPolicy(FixedWingConfig(threshold_counts=100, threshold_all_counts=200))
    assert pol.update(0, 250, 0.0, 0.0, 0.0, 10.0)[1]
    assert not FixedWingPolicy(FixedWingConfig(threshold_counts=100)).update(0, 250, 0.0, 0.0, 0.0, 10.0)[1]


def test_theta_r_against_theta_max(caplog):
    pol = FixedWingPolicy(FixedWingConfig(), theta_max=lambda alpha: math.radians(20.0) - alpha)
    with caplog.at_level(logging.INFO, logger="ssa_sim.ssa.fixed_wing"):
        assert not pol.theta_r_exceeded(math.radians(15.0), 0.0)
        assert pol.theta_r_exceeded(math.radians(15.0), math.radians(8.0))
        assert pol.theta_r_exceeded(math.radians(16.0), math.radians(8.0))
        assert not pol.theta_r_exceeded(None, 0.0)
    assert pol.theta_r_flags == 1 and sum("theta_r" in r.message for r in caplog.records) == 1
    assert FixedWingPolicy(FixedWingConfig(), theta_max=0.1).theta_r_exceeded(0.2, 0.0)
    with pytest.raises(ValueError):
        FixedWingPolicy(FixedWingConfig()).theta_r_exceeded(0.2, 0.0)


def test_theta_r_from_a_synthetic_obstacle_top():
    """An obstacle whose top is 8 rows above the level horizon at the image centre: theta_r = atan(8/fy)."""
    sky = np.ones((H, W), bool)
    top_row = 60 - 8  # row 52; the horizon is at v = 59.5, so its centre is 7.5 px above
    sky[top_row:, 78:82] = False
    cfg = SsaConfig(use_state=False, bin_mode="body", filter_tau_s=0.0)
    d = SsaPerception(CAM, cfg).process(sky, None, 0.0, 0.0, 1 / 30)
    # the highest ray is that of the columns next to the centre (u = 79, 80: x = +-0.5 / fx)
    expect = math.atan2((CAM.cy - top_row) / CAM.fy, math.hypot(1.0, 0.5 / CAM.fx))
    assert d.theta_r_rad == pytest.approx(expect, abs=1e-6)
    assert math.degrees(d.theta_r_rad) == pytest.approx(math.degrees(math.atan(7.5 / 80.0)), abs=1e-3)
    assert d.theta_r_centre_rad == pytest.approx(d.theta_r_rad)
