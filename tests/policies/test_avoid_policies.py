"""Issue 13's policies: deviation geometry and arbitration, the envelope's climb limit and link, the
two-way link's config rule, the load-time fit check and the summary's path keys."""

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.policies.adc_link import AdcLink
from ssa_sim.policies.deviate import CLIMB, DEVIATE, GOAL, SEARCH, bin_yaws_rad, choose_bin, free_directions
from ssa_sim.policies.raise_waypoint import FixedWingConfig
from ssa_sim.policies.registry import check_policy_fit, vehicle_limits
from ssa_sim.render.camera import CameraModel
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import experiment_from_dict, load_experiment
from ssa_sim.sim.results import build_summary
from ssa_sim.vehicles.registry import VEHICLES, load_vehicle_params

ROOT = Path(__file__).resolve().parents[2]
OPEN_FIELD = ROOT / "worlds" / "open_field.yaml"


def cfg_for(policy, kind, condition="with_state", **ssa):
    return experiment_from_dict({
        "name": "avoid", "world": str(OPEN_FIELD), "vehicle": kind, "segmenter": "ground_truth",
        "condition": condition, "duration_s": 3.0, "cruise_speed_mps": 10.0,
        "ssa": {"policy": policy, **ssa}, "output": {"plots": False},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 30}, {"x_m": 0, "y_m": 500}]},
    }, "avoid.yaml")  # fmt: skip


def test_bin_yaws_are_symmetric_and_right_positive():
    y = bin_yaws_rad(CameraModel(), 10)
    assert np.allclose(y, -y[::-1]) and np.all(np.diff(y) > 0)
    assert math.isclose(y[5], math.atan2(8.0, 80.0))  # half a 16 px bin right of the centre, fx = 80 px
    assert math.isclose(y[-1], math.atan2(72.0, 80.0))


def test_free_directions_need_room_for_the_body():
    blocked = np.array([0, 0, 0, 0, 1, 1, 0, 0, 0, 0], bool)
    assert free_directions(blocked, 0).tolist() == (~blocked).tolist()
    assert np.flatnonzero(free_directions(blocked, 1)).tolist() == [0, 1, 2, 7, 8, 9]
    assert not free_directions(np.ones(10, bool), 1).any()


def test_choose_bin_goes_to_the_goal_side_with_least_turn():
    yaws = bin_yaws_rad(CameraModel(), 10)
    free = free_directions(np.array([0, 0, 0, 0, 1, 1, 0, 0, 0, 0], bool), 1)
    assert choose_bin(free, yaws, 0.0) in (2, 7)  # straight ahead blocked: the nearest free either side
    assert choose_bin(free, yaws, math.radians(30)) == 7  # the goal lies right
    assert choose_bin(free, yaws, math.radians(-30)) == 2
    assert choose_bin(np.zeros(10, bool), yaws, 0.0) is None


def _frame_with_bins(sim, bins):
    f = sim.frame_input()
    det = f.detection
    b = np.asarray(bins, float)
    det = dataclasses.replace(det, bins=b, s_all=float(b.sum()), s_b_max=float(b[[4, 5]].max()))
    return dataclasses.replace(f, detection=det)


@pytest.mark.parametrize("policy", ["deviate", "ascend_or_deviate"])
def test_deviation_steers_to_the_free_side_and_rejoins(policy):
    sim = Simulation(cfg_for(policy, "helicopter"))
    sim.reset()
    pol = sim.policy
    near = 4 * pol.threshold  # far above the blocking threshold
    # only the path is blocked (centre and the bin left of it): deviate to the right, by the least turn
    f = _frame_with_bins(sim, [0, 0, 0, near, near, near, 0, 0, 0, 0])
    mode, heading = pol._steer(f, f.detection)
    rel = math.degrees(heading - f.est.yaw_rad)
    assert mode == DEVIATE and 20 < rel < 40
    assert pol._arbitrate(f, pol.rule.decide(pol._near(f.detection), 0.0, 0.0), mode) == DEVIATE
    # everything blocked: deviate searches (hover and yaw), ascend_or_deviate climbs
    f = _frame_with_bins(sim, [near] * 10)
    mode, _ = pol._steer(f, f.detection)
    assert mode == SEARCH
    d = pol.rule.decide(pol._near(f.detection), 0.0, 0.0)
    assert pol._arbitrate(f, d, mode) == (CLIMB if policy == "ascend_or_deviate" else SEARCH)
    # the far skyline (every bin at tau_b) blocks nothing: fly the leg
    f = _frame_with_bins(sim, [sim.cfg.ssa.tau_b_px] * 10)
    assert pol._steer(f, f.detection)[0] == GOAL


def test_goal_lies_ahead_on_the_leg():
    sim = Simulation(cfg_for("deviate", "helicopter"))
    sim.reset()
    pol = sim.policy
    assert sim.mission.target_index == 1  # flying the leg (0, 0) -> (0, 500)
    # 30 m beside the leg x = 0: the goal is back on the line, lookahead ahead of the projection
    g = pol.goal_xy(np.array([30.0, 100.0]))
    assert np.allclose(g, [0.0, 100.0 + pol.dcfg.lookahead_m])
    assert np.allclose(pol.goal_xy(np.array([0.0, 490.0])), [0.0, 500.0])  # clipped at the waypoint


def test_dither_moves_the_cruise_height_only():
    sim = Simulation(cfg_for("deviate", "helicopter", deviate={"dither_m": 0.5, "dither_period_s": 4.0}))
    sim.reset()
    pol = sim.policy
    wp = np.array([0.0, 500.0, 30.0])
    pol._time_s = 1.0  # a quarter period: the crest
    assert math.isclose(pol.command(wp, sim.loop.est, 10.0).target_enu_m[2], 30.5)
    pol._time_s = 3.0
    assert math.isclose(pol.command(wp, sim.loop.est, 10.0).target_enu_m[2], 29.5)


@pytest.mark.parametrize("policy", ["deviate", "ascend_or_deviate"])
def test_a_deviation_raises_the_height_floor_once_until_a_star(policy):
    sim = Simulation(cfg_for(policy, "helicopter", deviate={"rise_m": 3.0}))
    sim.reset()
    pol = sim.policy
    wp = np.array([0.0, 500.0, 30.0])
    near = 4 * pol.threshold
    path_blocked = [0, 0, 0, near, near, near, 0, 0, 0, 0]
    assert pol.command(wp, sim.loop.est, 10.0).target_enu_m[2] == 30.0  # cruise: the reference
    for _ in range(3):  # deviations one after another: the floor stays reference + rise, no ratchet
        pol.on_frame(_frame_with_bins(sim, path_blocked))
        assert pol.mode == DEVIATE
        assert math.isclose(pol.command(wp, sim.loop.est, 10.0).target_enu_m[2], 33.0)
        pol.on_frame(_frame_with_bins(sim, [0] * 10))
        assert pol.mode == GOAL
        assert math.isclose(pol.command(wp, sim.loop.est, 10.0).target_enu_m[2], 33.0)  # kept on the leg
    pol.on_waypoint(1, forced_height=True)  # a star forces the height down
    assert pol.command(wp, sim.loop.est, 10.0).target_enu_m[2] == 30.0


def test_envelope_limit_folds_in_the_autopilot_climb_clip():
    sim = Simulation(cfg_for("envelope", "fixed_wing", condition="no_state"))
    sim.reset()
    pol = sim.policy
    climb = sim.vehicle.climb_rate_max_mps
    lim12 = pol.theta_limit_rad(0.03, 12.0)
    assert math.isclose(lim12, min(sim.vehicle.theta_max_rad(0.03), math.asin(climb / 12.0)))
    assert pol.theta_limit_rad(0.03, pol.v_slow) > lim12  # slower climbs steeper
    assert math.isclose(pol.v_slow, sim.vehicle.min_speed_mps * 1.15)
    # no obstacle ahead: cruise airspeed and the mission's waypoint
    cmd = pol.command(np.array([0.0, 500.0, 30.0]), sim.loop.est, 12.0)
    assert cmd.speed_mps == 12.0 and np.allclose(cmd.target_enu_m, [0.0, 500.0, 30.0])
    pol._last_detect_s = pol._time_s  # just detected: slow to the minimum safe airspeed
    assert pol.command(np.array([0.0, 500.0, 30.0]), sim.loop.est, 12.0).speed_mps == pytest.approx(
        pol.v_slow
    )


def test_link_angle_channel_round_trips_to_a_count():
    link = AdcLink(FixedWingConfig(), 960.0, 9600.0)
    for deg in (-30.0, 0.0, 11.3, 45.0):
        back = link.decode_angle(link.encode_angle(math.radians(deg)))
        assert abs(math.degrees(back) - deg) <= 180.0 / 1024 / 2 + 1e-9


def test_two_way_link_needs_the_state():
    with pytest.raises(ConfigError) as e:
        cfg_for("envelope", "fixed_wing", condition="no_state", fixed_wing={"link": "two_way"})
    assert "ssa" in e.value.one_line() and "with_state" in str(e.value)
    assert cfg_for("envelope", "fixed_wing", fixed_wing={"link": "two_way"}).ssa.fixed_wing.link == "two_way"
    assert cfg_for("envelope", "fixed_wing", condition="no_state").ssa.fixed_wing.link == "one_way"


def _params(cfg):
    k = cfg.vehicle.kind
    return load_vehicle_params(VEHICLES[k].default_file, overrides=cfg.vehicle.params or None, kind=k)


@pytest.mark.parametrize(
    ("exp", "policy", "ok"),
    [("simple_path.yaml", "deviate", True), ("simple_path.yaml", "ascend_or_deviate", True),
     ("simple_path.yaml", "envelope", False), ("simple_path_fixed_wing.yaml", "envelope", True),
     ("simple_path_fixed_wing.yaml", "deviate", False), ("simple_path_fixed_wing.yaml", "ascend", False)],
)  # fmt: skip
def test_fit_check_at_load_names_file_and_field(exp, policy, ok):
    path = ROOT / "experiments" / exp
    if ok:
        cfg = load_experiment(path, [f"ssa.policy={policy}"])
        assert check_policy_fit(cfg, _params(cfg), path).name == policy
        return
    with pytest.raises(ConfigError) as e:  # at load, before anything is built
        load_experiment(path, [f"ssa.policy={policy}"])
    line = e.value.one_line()
    # the policy came from the command line, so the error names that --set (issue 30, item 11)
    assert (
        line.startswith(f"--set ssa.policy={policy}: ssa.policy: '{policy}' cannot fly the")
        and "\n" not in line
    )


def test_vehicle_limits_match_the_built_vehicles():
    from ssa_sim.vehicles.registry import make_vehicle

    for kind in sorted(VEHICLES):
        v = make_vehicle(kind)
        lim = vehicle_limits(kind, v.params)
        assert lim.min_speed_mps == v.min_speed_mps and lim.climb_rate_max_mps == v.climb_rate_max_mps


@pytest.mark.parametrize("policy", ["nope", "envelope"])
def test_cli_run_bad_policy_is_one_line_exit_2(policy, tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "ssa_sim", "run", str(ROOT / "experiments" / "simple_path.yaml"),
         "--set", f"ssa.policy={policy}", "--set", "duration_s=1", "--out", str(tmp_path / "o")],
        capture_output=True, text=True, cwd=ROOT, timeout=300,
    )  # fmt: skip
    err = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
    assert r.returncode == 2 and len(err) == 1 and "ssa.policy" in err[0]


def test_summary_has_path_length_and_flight_time():
    sim = Simulation(cfg_for("ascend_or_deviate", "helicopter"))
    res = sim.run()
    s = build_summary(sim.cfg, res)
    assert s["flight_time_s"] is None  # 3 s do not complete the mission
    tr = res.recorder.trajectory()
    xyz = np.stack([tr["x_m"], tr["y_m"], tr["z_m"]], 1)
    assert s["path_length_m"] == pytest.approx(np.linalg.norm(np.diff(xyz, axis=0), axis=1).sum(), abs=1e-5)
    assert s["path_length_m"] > 0


def _rising(memory, z0, dz, n, counts_at, yaw=0.0, dt=1 / 30):
    """Feed `memory` n frames rising by dz per frame from z0 (counts_at(z) -> (B,) counts); the reports."""
    return [memory.update(i * dt, z0 + i * dz, yaw, counts_at(z0 + i * dz)) for i in range(n)]


def test_crossing_memory_bounds_a_top_sinking_through_the_horizon():
    from ssa_sim.policies.deviate import CrossingMemory

    def mem():
        return CrossingMemory(10, 3.0, 1 / 30, rise_m=1.0, band_m=4.0, min_drop_px=15.0, yaw_tol_rad=0.1)

    top, k, b = 13.0, 20.0, 10.0  # a top at 13 m filling bin 6 by 20 px per metre above, 10 px behind it

    def roof(z):
        c = np.full(10, b)
        c[6] += k * max(0.0, top - z)
        return c

    zs = 10.0 + 0.05 * np.arange(90)  # 10 -> 14.5 m at 1.5 m/s
    reports = [(z, h) for z, h in zip(zs, _rising(mem(), 10.0, 0.05, 90, roof), strict=True) if h is not None]
    assert reports, "the top sinking through the horizon was not noticed"
    # an upper bound on the top, z + h >= 13 m, loose by the background (b / k = 0.5 m), and it does not
    # grow with the height gained above the top (the frames below are forgotten once reported)
    assert all(top - 1e-9 <= z + h <= top + b / k + 1e-6 for z, h in reports)
    # level flight, the same counts falling (the obstacle turning out of view): no rise, no report
    level = mem()
    assert all(level.update(i / 30, 10.0, 0.0, roof(10.0 + 0.05 * i)) is None for i in range(90))
    # a tall building 20 m above at 100 m: it shrinks by 12.8 px per metre, but its top stays far above
    assert not any(_rising(mem(), 10.0, 0.05, 90, lambda z: np.full(10, b) + 12.8 * (30.0 - z)))
    # a turn between the frames: bins no longer look the same way, nothing compared
    turning = mem()
    assert all(
        turning.update(i / 30, 10.0 + 0.05 * i, 0.05 * i, roof(10.0 + 0.05 * i)) is None for i in range(90)
    )


@pytest.mark.parametrize("policy", ["deviate", "ascend_or_deviate"])
def test_a_rise_past_a_top_lifts_the_floor_over_it(policy):
    on = {"crossing": True}
    sim = Simulation(cfg_for(policy, "helicopter", clearance_m=2.0, deviate=on))
    sim.reset()
    pol = sim.policy
    wp = np.array([0.0, 500.0, 30.0])
    f0 = sim.frame_input()
    top = 32.0  # 2 m above the 30 m reference, in a side bin (the path stays free: no deviation)
    bg = 10.0  # px of far skyline in the same bin: the bound on the top is loose by bg / 20 px per m

    def frame(i):
        z = 30.0 + 0.05 * i
        est = dataclasses.replace(f0.est, position_enu_m=np.array([0.0, 0.0, z]))
        b = np.zeros(10)
        b[8] = bg + 20.0 * max(0.0, top - z)
        det = dataclasses.replace(f0.detection, bins=b, s_all=float(b.sum()), s_b_max=0.0)
        return dataclasses.replace(f0, time_s=f0.time_s + i / 30, est=est, detection=det)

    up = np.array([0.0, 500.0, 40.0])  # a commanded rise (in flight: a deviation's floor, a climb's hold)
    for i in range(90):  # 30 -> 34.5 m
        f = frame(i)
        pol.on_frame(f)
        assert pol.mode == GOAL
        pol.command(up, f.est, 10.0)
    z = pol.command(wp, sim.loop.est, 10.0).target_enu_m[2]
    # clears the crossed top by ssa.clearance_m; the bound is loose by the background over the slope (and
    # a frame step where the pair straddles the top)
    assert top + 2.0 <= z <= top + 2.0 + bg / 20.0 + 0.2
    assert pol.summary()["crossing_floors"] >= 1
    pol.on_waypoint(1, forced_height=True)  # a star forces the height down, as for the deviation floor
    assert pol.command(wp, sim.loop.est, 10.0).target_enu_m[2] == 30.0
    # the same counts with no rise commanded: the estimate's "rise" is its noise, the camera did not move up
    level = Simulation(cfg_for(policy, "helicopter", clearance_m=2.0, deviate=on))
    level.reset()
    pol = level.policy
    for i in range(90):
        f = frame(i)
        pol.on_frame(f)
        pol.command(wp, f.est, 10.0)
    assert pol.summary()["crossing_floors"] == 0
    off = Simulation(cfg_for(policy, "helicopter", clearance_m=2.0))  # the default: off
    off.reset()
    assert off.policy.crossings is None


def test_crossing_settings_are_bounded():
    with pytest.raises(ConfigError, match="ssa.deviate.crossing_rise_m"):
        cfg_for("ascend_or_deviate", "helicopter", deviate={"crossing_rise_m": 0})
