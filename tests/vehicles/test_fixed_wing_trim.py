"""Trim of the JSBSim EasyStar, consistency of the Python performance model with JSBSim, frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ssa_sim.frames import G0
from ssa_sim.vehicles.trim import TrimError, trim


def test_trims_at_12_mps_level(fw):
    tr = fw.trim_result
    assert tr.airspeed_mps == 12.0
    assert tr.residual < 1e-4
    assert 0.0 < tr.alpha_rad < math.radians(5.0)
    assert 0.3 < tr.motor < 0.95
    assert abs(tr.elevator_rad) < math.radians(5.0)


def test_trimmed_state_stays_level_with_fixed_controls(fw):
    """No autopilot: JSBSim flown from the trim with the trim controls stays put for 5 s."""
    tr = fw.trim_result
    s0 = fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 80.0]), 0.0))
    fdm = fw.fdm
    fdm.set_controls(tr.pitch_cmd, 0.0, tr.motor)
    for _ in range(600):
        fdm.run()
    s = fdm.read_state(5.0)
    assert abs(s.position_enu_m[2] - 80.0) < 0.2
    assert abs(s.airspeed_mps - 12.0) < 0.05
    assert abs(s.pitch_rad - tr.theta_rad) < 1e-3
    # Heading north: y grows by ~60 m, x stays.
    assert s.position_enu_m[1] - s0.position_enu_m[1] == pytest.approx(60.0, abs=0.5)
    assert abs(s.position_enu_m[0]) < 0.05
    # Level unaccelerated flight: the accelerometers read ~(thrust - drag ~ 0, 0, -g) in body axes.
    f = s.specific_force_body_mps2
    assert np.linalg.norm(f) == pytest.approx(G0, rel=2e-3)
    assert f[2] < -0.99 * G0


def test_trim_alpha_grows_as_speed_drops(fw):
    slow, fast = trim(fw.fdm, 8.0), trim(fw.fdm, 15.0)
    assert slow.alpha_rad > fw.trim_result.alpha_rad > fast.alpha_rad
    assert slow.pitch_cmd > fast.pitch_cmd  # more up elevator when slow


def test_cannot_trim_beyond_top_speed(fw):
    with pytest.raises(TrimError):
        trim(fw.fdm, 25.0)


def test_theta_max_matches_jsbsim_full_throttle_climb(fw):
    """theta_max(alpha) from the XML tables is a steady climb JSBSim itself trims at full throttle."""
    alpha = 0.06
    gamma, v = fw.model.steady_climb(alpha, 1.0)
    tr = trim(fw.fdm, v, gamma)
    assert tr.motor == pytest.approx(1.0, abs=0.02)
    assert tr.alpha_rad == pytest.approx(alpha, abs=0.003)
    assert fw.model.theta_max_rad(alpha) == pytest.approx(gamma + alpha)
    # The vehicle caps it with the autopilot's pitch limit, and it is positive for usable alphas.
    cap = fw.params.autopilot.altitude.pitch_max_rad
    assert 0.0 < fw.theta_max_rad(0.03) <= cap
    assert fw.theta_max_rad(-0.5) == -math.pi / 2  # no lift: no steady flight at all


def test_stall_speed_is_easystar_like(fw):
    assert 5.0 < fw.model.stall_speed_mps() < 6.5


def test_heading_east_moves_east(fw):
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 80.0]), math.pi / 2))
    tr = fw.trim_result
    fw.fdm.set_controls(tr.pitch_cmd, 0.0, tr.motor)
    for _ in range(120):
        fw.fdm.run()
    s = fw.fdm.read_state(1.0)
    assert s.position_enu_m[0] == pytest.approx(12.0, abs=0.2)
    assert abs(s.position_enu_m[1]) < 0.05
    assert s.yaw_rad == pytest.approx(math.pi / 2, abs=1e-3)
    assert s.velocity_enu_mps[0] == pytest.approx(12.0, abs=0.05)
