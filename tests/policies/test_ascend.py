import logging
import math

import numpy as np
import pytest

from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.detector import Detector
from ssa_sim.policies.ascend import RotorcraftPolicy
from ssa_sim.policies.config import SsaConfig
from ssa_sim.render.camera import CameraModel

CAM = CameraModel()
H, W = CAM.height, CAM.width
BINNER = HorizonBinner(CAM, 10, "earth")
DEG = math.radians(1.0)


def detection(cfg, cols, unc_value=0.0):
    sky = np.ones((H, W), bool)
    sky[:, cols] = False
    unc = np.full((H, W), unc_value, np.float32)
    return Detector(cfg).update(BINNER.measure(sky, unc, 0.0, 0.0), 0.1)


CFG = SsaConfig(filter_tau_s=0.0, tau_all_px=500.0, tau_b_px=100.0, uncertainty_limit=0.3)


def test_clear_view_keeps_the_mission():
    d = RotorcraftPolicy(CFG).decide(detection(CFG, []), 0.0, 0.0)
    assert not d.ascend and d.reason == "clear"


def test_s_all_rule():
    cols = [0, 1, 16, 17, 32, 33, 112, 113, 128, 129]  # 600 px outside the centre bins
    d = RotorcraftPolicy(CFG).decide(detection(CFG, cols), 0.0, 0.0)
    assert d.ascend and d.reason == "s_all"


def test_centre_bin_rule_and_side_bins():
    pol = RotorcraftPolicy(CFG)
    assert pol.decide(detection(CFG, [70, 71]), 0.0, 0.0).reason == "centre_bin"  # bin 4, 120 px
    assert not pol.decide(detection(CFG, [150, 151]), 0.0, 0.0).ascend  # bin 9 is not a centre bin


def test_no_state_attitude_gate():
    cfg = CFG.model_copy(update={"use_state": False, "no_state_gate_deg": 3.0})
    det = detection(cfg, [70, 71])
    pol = RotorcraftPolicy(cfg)
    assert pol.decide(det, 1.0 * DEG, -2.0 * DEG).ascend
    for roll, pitch in ((4 * DEG, 0.0), (0.0, -4 * DEG), (0.0, 5 * DEG)):
        d = pol.decide(det, roll, pitch)
        assert not d.ascend and d.gated and d.reason == "attitude_gate"
    # with state, the same attitude does not gate
    assert RotorcraftPolicy(CFG).decide(detection(CFG, [70, 71]), 0.0, 5 * DEG).ascend


def test_uncertain_detections_are_refused_and_logged(caplog):
    pol = RotorcraftPolicy(CFG)
    with caplog.at_level(logging.INFO, logger="ssa_sim.policies.ascend"):
        d = pol.decide(detection(CFG, [70, 71], unc_value=0.45), 0.0, 0.0)
        pol.decide(detection(CFG, [70, 71], unc_value=0.45), 0.0, 0.0)  # logged once, at onset
    assert not d.ascend and d.refused_uncertain and d.reason == "uncertain"
    assert d.uncertain_fraction == pytest.approx(0.45) and d.uncertainty_sum > 0
    assert sum("climb refused" in r.message for r in caplog.records) == 1
    assert pol.decide(detection(CFG, [70, 71], unc_value=0.1), 0.0, 0.0).ascend
    lenient = CFG.model_copy(update={"uncertainty_limit": None})
    assert RotorcraftPolicy(lenient).decide(detection(lenient, [70, 71], unc_value=0.45), 0.0, 0.0).ascend


def test_nav_command_slow_climb_and_height_hold():
    pol = RotorcraftPolicy(CFG)
    wp = np.array([100.0, 200.0, 10.0])
    up = pol.decide(detection(CFG, [70, 71]), 0.0, 0.0)
    cmd = pol.nav_command(up, wp, est_height_m=12.0, cruise_speed_mps=10.0)
    assert cmd.speed_mps == 0.2 and cmd.climb_rate_mps == CFG.climb_rate_mps
    np.testing.assert_allclose(cmd.target_enu_m[:2], wp[:2])
    pol.nav_command(up, wp, est_height_m=25.0, cruise_speed_mps=10.0)
    clear = pol.decide(detection(CFG, []), 0.0, 0.0)
    cmd = pol.nav_command(clear, wp, est_height_m=25.3, cruise_speed_mps=10.0)
    assert cmd.speed_mps == 10.0 and cmd.climb_rate_mps is None
    assert cmd.target_enu_m[2] == 25.0  # holds the height the climb reached, not the waypoint's 10 m
    assert pol.nav_command(clear, np.array([0, 0, 250.0]), 25.0, 10.0).target_enu_m[2] == 250.0
    pol.release_hold()  # a forced-height waypoint
    assert pol.nav_command(clear, wp, 25.0, 10.0).target_enu_m[2] == 10.0


def test_filter_lag_makes_the_climb_overshoot():
    """A wall whose top sinks below the horizon as the vehicle climbs: with the filter it keeps climbing
    past the height at which the raw detection drops below the threshold."""

    def run(tau):
        cfg = SsaConfig(filter_tau_s=tau, tau_b_px=100.0, uncertainty_limit=None)
        det, pol = Detector(cfg), RotorcraftPolicy(cfg)
        z, wall_top, dt = 10.0, 30.0, 1.0 / 30.0
        raw_clear_at = None
        for _ in range(3000):
            rows = int(max(0.0, wall_top - z) * 2.0)  # obstacle rows above the horizon
            sky = np.ones((H, W), bool)
            sky[60 - min(rows, 60) : 60, 64:96] = False  # centre bins 4 and 5
            d = det.update(BINNER.measure(sky, None, 0.0, 0.0), dt)
            if raw_clear_at is None and d.bins_raw.max() <= cfg.tau_b_px:
                raw_clear_at = z
            if not pol.decide(d, 0.0, 0.0).ascend:
                if z > 10.0:
                    break
                continue
            z += cfg.climb_rate_mps * dt
        return z, raw_clear_at

    z_nofilter, clear_at = run(0.0)
    z_filter, _ = run(1.0)
    assert z_nofilter == pytest.approx(clear_at, abs=0.05)
    assert z_filter > z_nofilter + 0.5


def test_clearance_margin_is_climbed_slowly_before_cruising():
    """After a climb the hold is the reached height plus clearance_m, and the vehicle stays slow (climbing)
    until it is within the tolerance of it; then it cruises at the hold."""
    cfg = CFG.model_copy(update={"clearance_m": 2.0, "clearance_tolerance_m": 0.3})
    pol = RotorcraftPolicy(cfg)
    wp = np.array([100.0, 200.0, 10.0])
    up = pol.decide(detection(cfg, [70, 71]), 0.0, 0.0)
    assert up.ascend
    pol.nav_command(up, wp, est_height_m=30.0, cruise_speed_mps=10.0)
    clear = pol.decide(detection(cfg, []), 0.0, 0.0)
    cmd = pol.nav_command(clear, wp, est_height_m=30.1, cruise_speed_mps=10.0)
    assert cmd.target_enu_m[2] == pytest.approx(32.0)
    assert cmd.speed_mps == cfg.slow_speed_mps and cmd.climb_rate_mps == cfg.climb_rate_mps
    cmd = pol.nav_command(clear, wp, est_height_m=31.8, cruise_speed_mps=10.0)
    assert cmd.speed_mps == 10.0 and cmd.climb_rate_mps is None and cmd.target_enu_m[2] == pytest.approx(32.0)
    # the margin does not stack on repeated short climbs: the hold stays clearance_m above the highest point
    pol.nav_command(up, wp, est_height_m=31.0, cruise_speed_mps=10.0)
    assert pol.hold_height_m == pytest.approx(33.0)
    # without a margin the hold is the reached height and the vehicle cruises at once (the paper's rule)
    plain = RotorcraftPolicy(CFG)
    plain.nav_command(up, wp, est_height_m=30.0, cruise_speed_mps=10.0)
    cmd = plain.nav_command(clear, wp, est_height_m=30.0, cruise_speed_mps=10.0)
    assert cmd.target_enu_m[2] == 30.0 and cmd.speed_mps == 10.0


def test_climb_stop_fraction_keeps_a_climb_going_below_tau_b():
    """Hysteresis: a climb started above tau_b goes on while a centre S_b stays above f tau_b; a detection
    of the same size does not START a climb, and f = 1 is the paper's rule."""
    cfg = CFG.model_copy(update={"climb_stop_fraction": 0.3})
    pol = RotorcraftPolicy(cfg)
    big, small = detection(cfg, [70, 71]), detection(cfg, [70])  # 120 px, 60 px in centre bin 4
    assert big.s_b_max > cfg.tau_b_px > small.s_b_max > 0.3 * cfg.tau_b_px
    assert not pol.decide(small, 0.0, 0.0).ascend  # below tau_b: no climb starts
    assert pol.decide(big, 0.0, 0.0).ascend
    assert pol.decide(small, 0.0, 0.0).ascend  # still above 0.3 tau_b: the climb goes on
    assert not pol.decide(detection(cfg, []), 0.0, 0.0).ascend
    assert not pol.decide(small, 0.0, 0.0).ascend  # ended: the small one does not restart it
    paper = RotorcraftPolicy(CFG)
    assert paper.decide(big, 0.0, 0.0).ascend and not paper.decide(small, 0.0, 0.0).ascend


def test_uncertainty_starts_only_does_not_end_a_climb():
    """With uncertainty_starts_only (the default) an uncertain detection cannot start a climb but does not
    end one that a confident detection started; without it, it ends the climb."""
    sure, unsure = detection(CFG, [70, 71], unc_value=0.1), detection(CFG, [70, 71], unc_value=0.45)
    cfg = CFG.model_copy(update={"uncertainty_starts_only": True})
    pol = RotorcraftPolicy(cfg)
    assert pol.decide(unsure, 0.0, 0.0).refused_uncertain  # cannot start
    assert pol.decide(sure, 0.0, 0.0).ascend
    d = pol.decide(unsure, 0.0, 0.0)
    assert d.ascend and not d.refused_uncertain  # goes on
    old = RotorcraftPolicy(CFG.model_copy(update={"uncertainty_starts_only": False}))
    assert old.decide(sure, 0.0, 0.0).ascend
    assert old.decide(unsure, 0.0, 0.0).refused_uncertain
