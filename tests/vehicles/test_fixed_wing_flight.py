"""The EasyStar with its autopilot: altitude/airspeed hold, waypoints with climbs, stall recovery."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vehicle_helpers import DT, arr, fly

from ssa_sim.errors import DivergedError, SimulationError
from ssa_sim.state import NavCommand, VehicleState
from ssa_sim.vehicles import make_vehicle


def level_start(height: float, yaw: float = 0.0, speed: float = 12.0) -> VehicleState:
    """What the simulation loop passes: position, velocity along the heading, attitude zero."""
    return VehicleState(
        position_enu_m=np.array([0.0, 0.0, height]),
        velocity_enu_mps=speed * np.array([math.sin(yaw), math.cos(yaw), 0.0]),
        yaw_rad=yaw,
    )


def test_holds_altitude_and_airspeed_for_120_s(fw):
    fw.reset(level_start(50.0))
    states = fly(fw, NavCommand(np.array([0.0, 5000.0, 50.0]), 12.0), 120.0)
    h, v = arr(states, "height_m"), arr(states, "airspeed_mps")
    assert np.all(np.abs(h - 50.0) < 1.0), (h.min(), h.max())
    assert np.all(np.abs(v - 12.0) < 0.5), (v.min(), v.max())
    # and it settles well inside the band
    assert np.all(np.abs(h[-1200:] - 50.0) < 0.05)
    assert np.all(np.abs(v[-1200:] - 12.0) < 0.05)


def test_flies_square_with_25_m_climbs_and_descents(fw):
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 30.0]), 0.0))
    side = 200.0
    wps = [(0.0, side, 55.0), (side, side, 30.0), (side, 0.0, 55.0), (0.0, 0.0, 30.0)]
    state, reached, hist = fw.state, [], []
    for wp in wps:
        cmd = NavCommand(np.array(wp), 12.0)
        for _ in range(int(60 / DT)):
            state = fw.step(cmd, state, DT)
            hist.append(state)
            if math.hypot(wp[0] - state.position_enu_m[0], wp[1] - state.position_enu_m[1]) < 15.0:
                reached.append((state.time_s, state.height_m))
                break
    assert len(reached) == 4, reached
    # Each 25 m height change is completed by the time the 200 m leg is flown.
    for (_, h), wp in zip(reached, wps, strict=True):
        assert h == pytest.approx(wp[2], abs=1.5)
    roll = arr(hist, "roll_rad")
    bank_max = fw.params.autopilot.lateral.bank_max_rad
    assert np.max(np.abs(roll)) < bank_max + math.radians(8.0)  # rudder-only bank overshoots a little
    assert np.max(np.abs(roll)) > 0.5 * bank_max  # and it does bank to turn
    v = arr(hist, "airspeed_mps")
    assert v.min() > fw.params.autopilot.stall.v_min_mps


@pytest.mark.parametrize(
    ("pitch_deg", "gamma_deg"),
    [
        (20.0, 0.0),
        (64.0, 60.0),
    ],  # stalled nose-high (alpha 20 deg); zooming up at 60 deg, running out of speed
)
def test_recovers_from_stall_speed_approach(fw, pitch_deg, gamma_deg):
    g = math.radians(gamma_deg)
    fw.reset(VehicleState(
        position_enu_m=np.array([0.0, 0.0, 50.0]),
        velocity_enu_mps=6.0 * np.array([0.0, math.cos(g), math.sin(g)]),
        pitch_rad=math.radians(pitch_deg),
    ))  # fmt: skip
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0), 20.0)
    h, v = arr(states, "height_m"), arr(states, "airspeed_mps")
    t_fast = next(s.time_s for s in states if s.airspeed_mps > 10.0)
    assert t_fast < 3.0  # speed regained quickly
    assert h.min() > 50.0 - 5.0  # without losing more than 5 m
    assert abs(h[-1] - 50.0) < 1.0 and abs(v[-1] - 12.0) < 0.5  # back to normal flight
    assert np.all(np.isfinite(h))


def test_stall_protection_refuses_to_slow_below_v_min(fw):
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 50.0]), 0.0))
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, 50.0]), 3.0), 30.0)  # asks for 3 m/s
    v = arr(states, "airspeed_mps")
    v_min = fw.params.autopilot.stall.v_min_mps
    assert v[-600:].min() > v_min - 0.5
    assert np.max(arr(states, "alpha_rad")) < fw.model.stall_alpha_rad()


def test_climb_rate_override_and_limit(fw):
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 50.0]), 0.0))
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0, climb_rate_mps=1.5), 20.0)
    vz = np.array([s.velocity_enu_mps[2] for s in states])
    assert np.mean(vz[-600:]) == pytest.approx(1.5, abs=0.15)
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0, climb_rate_mps=20.0), 15.0)
    vz = np.array([s.velocity_enu_mps[2] for s in states])
    assert np.max(vz[-600:]) < fw.params.autopilot.altitude.climb_max_mps + 0.3


def test_teleport_after_crash_keeps_flying(fw):
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 50.0]), 0.3))
    fly(fw, NavCommand(np.array([1000.0, 3000.0, 50.0]), 12.0), 5.0)
    t = fw.state.time_s
    s = fw.teleport(np.array([40.0, 60.0, 35.0]))
    assert np.allclose(s.position_enu_m, [40.0, 60.0, 35.0], atol=1e-6)
    assert s.time_s == pytest.approx(t)
    assert fw.params.autopilot.stall.v_min_mps < s.airspeed_mps < 20.0
    states = fly(fw, NavCommand(np.array([40.0, 3000.0, 35.0]), 12.0), 30.0)
    assert states[0].time_s == pytest.approx(t + DT)
    assert abs(states[-1].height_m - 35.0) < 1.0


def test_dt_must_be_whole_physics_steps(fw):
    fw.reset(level_start(50.0))
    cmd = NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0)
    s = fw.step(cmd, fw.state, 3 * DT)  # whole multiple: fine
    assert s.time_s == pytest.approx(3 * DT)
    with pytest.raises(ValueError, match="whole multiple"):
        fw.step(cmd, fw.state, 0.01)


def test_nan_navigation_diverges_cleanly(fw):
    fw.reset(level_start(50.0))
    bad = fw.state.copy()
    bad.pitch_rad = float("nan")
    with pytest.raises(DivergedError):
        for _ in range(10):
            fw.step(NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0), bad, DT)


def test_same_seed_same_trajectory():
    runs = []
    for _ in range(2):
        v = make_vehicle("fixed_wing", seed=7)
        v.reset(level_start(40.0, 0.5))
        states = fly(v, NavCommand(np.array([300.0, 100.0, 60.0]), 11.0), 20.0)
        runs.append(np.array([np.r_[s.position_enu_m, s.velocity_enu_mps, s.roll_rad, s.pitch_rad, s.yaw_rad]
                              for s in states]))  # fmt: skip
    assert np.array_equal(runs[0], runs[1])


def test_jsbsim_false_becomes_simulation_error(fw, monkeypatch):
    fw.reset(level_start(50.0))
    monkeypatch.setattr(fw.fdm, "_run", lambda: False)
    with pytest.raises(SimulationError, match="run\\(\\) returned False"):
        fw.step(NavCommand(np.array([0.0, 3000.0, 50.0]), 12.0), fw.state, DT)


def test_flying_through_the_ground_plane_does_not_crash_jsbsim(fw):
    """No contact points: ground contact is the loop's business; JSBSim just keeps flying below z = 0."""
    fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 5.0]), 0.0))
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, -40.0]), 12.0), 25.0)
    assert states[-1].height_m < -20.0
    assert np.all(np.isfinite(arr(states, "height_m")))


def test_start_from_standstill_in_the_air_does_not_diverge(fw):
    fw.reset(VehicleState(position_enu_m=np.array([0.0, 0.0, 100.0])))
    states = fly(fw, NavCommand(np.array([0.0, 3000.0, 100.0]), 12.0), 30.0)
    assert abs(states[-1].airspeed_mps - 12.0) < 0.5
    assert arr(states, "height_m").min() > 60.0
