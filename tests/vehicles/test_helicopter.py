"""The kinematic helicopter: hover, waypoints, slow-down, tilt-to-accelerate, consistent IMU signals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vehicle_helpers import DT, arr, fly

from ssa_sim.frames import G0, rot_enu_from_body
from ssa_sim.state import NavCommand, VehicleState
from ssa_sim.vehicles import make_vehicle


def start(heli, pos=(0.0, 0.0, 10.0), yaw=0.0, vel=(0.0, 0.0, 0.0)):
    return heli.reset(VehicleState(position_enu_m=np.array(pos), velocity_enu_mps=np.array(vel), yaw_rad=yaw))


def test_hovers_in_place(heli):
    start(heli)
    states = fly(heli, NavCommand(np.array([0.0, 0.0, 10.0]), 10.0), 30.0)
    p = np.array([s.position_enu_m for s in states])
    assert np.max(np.abs(p - [0.0, 0.0, 10.0])) < 1e-6
    assert np.allclose(states[-1].specific_force_body_mps2, [0.0, 0.0, -G0])
    assert abs(states[-1].pitch_rad) < 1e-9 and abs(states[-1].roll_rad) < 1e-9


def test_flies_waypoints_with_height_changes(heli):
    start(heli)
    wps = [(0.0, 100.0, 10.0), (100.0, 100.0, 30.0), (100.0, 0.0, 10.0), (0.0, 0.0, 10.0)]
    state = heli.state
    for wp in wps:
        state = fly(heli, NavCommand(np.array(wp), 10.0), 45.0, state)[-1]
        assert np.allclose(state.position_enu_m, wp, atol=0.3), (wp, state.position_enu_m)
    cruise = fly(heli, NavCommand(np.array([0.0, 400.0, 10.0]), 10.0), 25.0, state)
    speed = np.hypot(*np.array([s.velocity_enu_mps[:2] for s in cruise[-600:]]).T)
    assert np.allclose(speed, 10.0, atol=0.05)
    # yawed to face the leg (north)
    assert abs(cruise[-1].yaw_rad) < 0.01


def test_yaws_before_advancing(heli):
    start(heli, yaw=0.0)
    states = fly(heli, NavCommand(np.array([100.0, 0.0, 10.0]), 10.0), 1.0)  # target due east
    assert abs(states[-1].position_enu_m[0]) < 0.2  # still turning: barely moved
    assert states[-1].yaw_rad > 0.5


def test_slows_to_0p2_mps_on_command(heli):
    start(heli, vel=(0.0, 10.0, 0.0))
    fly(heli, NavCommand(np.array([0.0, 1000.0, 10.0]), 10.0), 5.0)
    states = fly(heli, NavCommand(np.array([0.0, 1000.0, 10.0]), 0.2, climb_rate_mps=1.0), 15.0)
    speed = np.hypot(*np.array([s.velocity_enu_mps[:2] for s in states[-240:]]).T)
    assert np.allclose(speed, 0.2, atol=0.02)
    vz = np.array([s.velocity_enu_mps[2] for s in states[-240:]])
    assert np.allclose(vz, 1.0, atol=0.02)


def test_pitches_down_to_accelerate_and_up_to_brake(heli):
    start(heli)
    acc = fly(heli, NavCommand(np.array([0.0, 1000.0, 10.0]), 10.0), 3.0)
    assert min(arr(acc, "pitch_rad")) < -math.radians(10.0)  # nose down
    assert max(arr(acc, "pitch_rad")) <= 1e-9
    fly(heli, NavCommand(np.array([0.0, 1000.0, 10.0]), 10.0), 10.0)
    brake = fly(heli, NavCommand(np.array([0.0, 1000.0, 10.0]), 0.2), 3.0)
    assert max(arr(brake, "pitch_rad")) > math.radians(10.0)  # nose up
    tilt = heli.params.tilt_max_rad
    assert np.max(np.abs(arr(acc + brake, "pitch_rad"))) <= tilt + 1e-9


def test_climb_and_descent_limits(heli):
    p = heli.params
    start(heli)
    up = fly(heli, NavCommand(np.array([0.0, 0.0, 200.0]), 0.0), 20.0)
    assert max(s.velocity_enu_mps[2] for s in up) == pytest.approx(p.climb_max_mps, abs=0.02)
    down = fly(heli, NavCommand(np.array([0.0, 0.0, 0.0]), 0.0), 20.0)
    assert min(s.velocity_enu_mps[2] for s in down) == pytest.approx(-p.descent_max_mps, abs=0.02)


def test_specific_force_and_body_rates_are_consistent_with_motion(heli):
    start(heli)
    states = fly(heli, NavCommand(np.array([60.0, 80.0, 20.0]), 10.0), 12.0)
    for a, b in zip(states[100:-1:50], states[101::50], strict=True):
        acc_enu = (b.velocity_enu_mps - a.velocity_enu_mps) / DT
        f_enu = rot_enu_from_body(b.roll_rad, b.pitch_rad, b.yaw_rad) @ b.specific_force_body_mps2
        assert np.allclose(f_enu + [0.0, 0.0, -G0], acc_enu, atol=1e-6)
        # body rates integrate to the attitude change: R_a^T R_b ~ I + skew(omega dt)
        ra = rot_enu_from_body(a.roll_rad, a.pitch_rad, a.yaw_rad)
        rb = rot_enu_from_body(b.roll_rad, b.pitch_rad, b.yaw_rad)
        d = ra.T @ rb
        omega = np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]]) / (2 * DT)
        assert np.allclose(omega, b.body_rates_radps, atol=2e-3)


def test_every_step_returns_a_new_state(heli):
    s0 = start(heli)
    s1 = heli.step(NavCommand(np.array([0.0, 50.0, 10.0]), 5.0), s0, DT)
    s2 = heli.step(NavCommand(np.array([0.0, 50.0, 10.0]), 5.0), s1, DT)
    assert s1 is not s2 and s1.time_s < s2.time_s
    assert s2.position_enu_m[1] > s1.position_enu_m[1] > s0.position_enu_m[1]


def test_teleport_keeps_heading_and_horizontal_speed(heli):
    start(heli, vel=(0.0, 5.0, 1.0))
    s = heli.teleport(np.array([5.0, 6.0, 40.0]))
    assert np.allclose(s.position_enu_m, [5.0, 6.0, 40.0])
    assert np.allclose(s.velocity_enu_mps, [0.0, 5.0, 0.0])


def test_same_seed_same_trajectory():
    runs = []
    for _ in range(2):
        h = make_vehicle("helicopter", seed=3)
        start(h, yaw=1.0)
        states = fly(h, NavCommand(np.array([50.0, -30.0, 25.0]), 8.0), 15.0)
        runs.append(np.array([np.r_[s.position_enu_m, s.velocity_enu_mps, s.roll_rad, s.pitch_rad, s.yaw_rad]
                              for s in states]))  # fmt: skip
    assert np.array_equal(runs[0], runs[1])


def test_estimated_state_drives_the_autopilot(heli):
    """The autopilot acts on nav, not on the truth: a 5 m height error in nav shifts the true height."""
    start(heli)

    class Nav:
        def __init__(self, s):
            self.position_enu_m = s.position_enu_m + [0.0, 0.0, 5.0]
            self.velocity_enu_mps = s.velocity_enu_mps
            self.roll_rad, self.pitch_rad, self.yaw_rad = s.roll_rad, s.pitch_rad, s.yaw_rad
            self.body_rates_radps = s.body_rates_radps

    states = fly(heli, NavCommand(np.array([0.0, 0.0, 10.0]), 0.0), 20.0, nav_fn=Nav)
    assert states[-1].height_m == pytest.approx(5.0, abs=0.05)
