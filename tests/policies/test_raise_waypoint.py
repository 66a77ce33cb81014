import logging
import math

import numpy as np
import pytest

from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.detector import SsaPerception
from ssa_sim.policies.adc_link import AdcLink
from ssa_sim.policies.config import SsaConfig
from ssa_sim.policies.raise_waypoint import FixedWingConfig, FixedWingPolicy
from ssa_sim.render.camera import CameraModel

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
    pol = FixedWingPolicy(
        SsaConfig(fixed_wing=FixedWingConfig(threshold_counts=100, pitch_up_window_deg=None))
    )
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
    with caplog.at_level(logging.INFO, logger="ssa_sim.policies.raise_waypoint"):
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


def test_pitch_window_is_asymmetric_by_default():
    """Nose-up (climbing) does not stop the raising; nose-down beyond -5 deg and roll beyond 5 deg do."""
    pol = FixedWingPolicy(FixedWingConfig(threshold_counts=100))
    assert pol.update(300, 0, 0.0, 8 * DEG, 10.0, 10.0) == (10.5, True)  # a climb attitude
    assert pol.update(300, 0, 0.0, 20 * DEG, 10.0, 10.0)[1]  # the closed upper end
    assert not pol.update(300, 0, 0.0, 20.5 * DEG, 10.0, 10.0)[1]
    assert not pol.update(300, 0, 0.0, -5.5 * DEG, 10.0, 10.0)[1]  # nose down: ground above the horizon
    assert pol.update(300, 0, 0.0, -5 * DEG, 10.0, 10.0)[1]
    assert not pol.update(300, 0, 5.5 * DEG, 8 * DEG, 10.0, 10.0)[1]
    assert not pol.update(300, 0, -5.5 * DEG, 0.0, 10.0, 10.0)[1]
    assert pol.raises == 3


@pytest.mark.parametrize("up", [None, 5.0])
def test_paper_symmetric_window_available(up):
    pol = FixedWingPolicy(FixedWingConfig(threshold_counts=100, pitch_up_window_deg=up))
    assert pol.update(300, 0, 0.0, 5 * DEG, 0.0, 10.0)[1]
    assert not pol.update(300, 0, 0.0, 5.5 * DEG, 0.0, 10.0)[1]
    assert not pol.update(300, 0, 0.0, -5.5 * DEG, 0.0, 10.0)[1]


def test_alpha_filter_is_a_first_order_low_pass():
    pol = FixedWingPolicy(FixedWingConfig(alpha_filter_tau_s=2.0))
    assert pol.alpha_filtered_rad is None
    assert pol.filter_alpha(0.03, 1 / 30) == pytest.approx(0.03)  # the first sample initialises
    a = 0.0
    for _ in range(60):  # a 2 s step to 0.1 rad: 1 - exp(-1) of the way
        a = pol.filter_alpha(0.1, 1 / 30)
    assert a == pytest.approx(0.03 + 0.07 * (1 - math.exp(-1.0)), rel=1e-9)
    # a one-frame spike (a gust) moves it by only dt / tau of the spike
    before = a
    spike = pol.filter_alpha(-0.3, 1 / 30)
    assert abs(spike - before) == pytest.approx((before + 0.3) * (1 - math.exp(-1 / 60)), rel=1e-9)
    raw = FixedWingPolicy(FixedWingConfig(alpha_filter_tau_s=0.0))
    raw.filter_alpha(0.1, 1 / 30)
    assert raw.filter_alpha(-0.3, 1 / 30) == -0.3
    with pytest.raises(ValueError):
        pol.filter_alpha(float("nan"), 1 / 30)
    pol.reset()
    assert pol.alpha_filtered_rad is None


def test_theta_r_flag_with_the_filtered_alpha_ignores_an_alpha_spike():
    """theta_max steep in alpha (like the EasyStar's): a one-frame alpha dip must not raise the flag."""
    theta_max = lambda alpha: math.radians(17.0) + 10.0 * (alpha - math.radians(1.7))  # noqa: E731
    pol = FixedWingPolicy(FixedWingConfig(), theta_max=theta_max)
    for _ in range(90):
        a = pol.filter_alpha(math.radians(1.7), 1 / 30)
    assert not pol.theta_r_exceeded(math.radians(15.0), a)
    dip = math.radians(1.7 - 1.0)
    assert pol.theta_r_exceeded(math.radians(15.0), dip)  # unfiltered it would flag (theta_max 7 deg)
    pol.reset()
    for _ in range(90):
        a = pol.filter_alpha(math.radians(1.7), 1 / 30)
    a = pol.filter_alpha(dip, 1 / 30)
    assert not pol.theta_r_exceeded(math.radians(15.0), a)


def test_raise_lead_cap_keeps_the_waypoint_near_the_aircraft():
    cfg = FixedWingConfig(threshold_counts=100, raise_mode="to_aircraft_height", raise_lead_max_m=10.0)
    pol = FixedWingPolicy(cfg)
    z = 0.0
    for _ in range(100):  # 100 frames of detection, the aircraft stays at 20 m
        z, raised = pol.update(300, 0, 0.0, 8 * DEG, z, 20.0)
        assert raised
    assert z == pytest.approx(30.0)  # not 20 + 50 m
    assert pol.update(300, 0, 0.0, 0.0, 45.0, 20.0) == (45.0, True)  # a higher waypoint is never lowered
    uncapped = FixedWingPolicy(FixedWingConfig(threshold_counts=100, raise_mode="to_aircraft_height"))
    z = 0.0
    for _ in range(100):
        z, _ = uncapped.update(300, 0, 0.0, 0.0, z, 20.0)
    assert z == pytest.approx(70.0)


# ---- loop level: the crash explanation (small stand-ins for the aircraft and the renderer) ----------
class _StandInPlane:
    """Level, kinematic, flies at cmd.speed towards the target at constant height (no climb)."""

    physics_hz = 120.0
    body_radius_m = 0.5

    def __init__(self, theta_max_rad: float):
        from ssa_sim.state import VehicleState

        self.state = VehicleState()
        self._theta_max = theta_max_rad

    def theta_max_rad(self, alpha_rad):
        return self._theta_max

    climb_rate_max_mps = 2.5
    min_speed_mps = 8.0

    def initial_state(self, position_enu, yaw_rad, speed_mps):
        from ssa_sim.frames import forward_enu
        from ssa_sim.state import VehicleState

        return VehicleState(
            position_enu_m=np.asarray(position_enu, float).copy(),
            velocity_enu_mps=speed_mps * forward_enu(yaw_rad),
            yaw_rad=yaw_rad,
            airspeed_mps=speed_mps,
        )

    def reset(self, s):
        self.state = s.copy()

    def teleport(self, p):
        self.state.position_enu_m = np.asarray(p, float).copy()

    def step(self, cmd, nav, dt):
        s = self.state.copy()
        v = np.array([cmd.speed_mps, 0.0, 0.0])
        s.position_enu_m = s.position_enu_m + v * dt
        s.velocity_enu_mps, s.yaw_rad, s.time_s = v, math.pi / 2, s.time_s + dt
        self.state = s
        return s


class _StandInRenderer:
    """Obstacle pixels from row 20 down in the middle columns when a wall within 60 m ahead is higher."""

    def __init__(self, world, camera, sky, seed=0):
        self.world, self.camera = world, camera

    def render(self, p, roll, pitch, yaw):
        from types import SimpleNamespace

        h, w = self.camera.height, self.camera.width
        sky = np.ones((h, w), bool)
        if any(self.world.top_height_m(p[0] + d, p[1], 3.0) > p[2] for d in (10, 30, 60)):
            sky[20:, w // 2 - 40 : w // 2 + 40] = False
        return SimpleNamespace(rgb=np.zeros((h, w, 3), np.uint8), sky_mask=sky)


@pytest.mark.parametrize(
    "theta_max_deg, min_lead_s, explained, geometric", [(3.0, 0.5, True, True), (60.0, 0.5, False, False),
                                                        (3.0, 9.0, False, True)]
)  # fmt: skip
def test_crash_explained_by_theta_r(tmp_path, theta_max_deg, min_lead_s, explained, geometric):
    """A wall 25 m high at x = 150, the plane level at 10 m without avoidance: seen from 60 m ahead at a
    true relative pitch of atan(15 / ~55) ~ 15 deg and at ~26 deg above the level horizon (row 20).
    theta_max 3 deg: flagged and explained both ways; 60 deg: neither. A flag raised only in the last
    explain_min_lead_s (here 9 s: the wall is in view ~5 s before the impact) does not explain it."""
    import yaml

    from ssa_sim.sim.core import Simulation
    from ssa_sim.sim.experiment import experiment_from_dict
    from ssa_sim.sim.parts import cached_world
    from ssa_sim.sim.results import build_summary

    plane = _StandInPlane(math.radians(theta_max_deg))
    world = tmp_path / "wall.yaml"
    world.write_text(yaml.safe_dump({"name": "wall", "boxes": [
        {"name": "wall", "x": 150, "y": 0, "w": 10, "d": 60, "height": 25}]}))  # fmt: skip
    cfg = experiment_from_dict({
        "name": "t", "world": str(world), "vehicle": "fixed_wing", "condition": "no_state",
        "segmenter": "ground_truth", "duration_s": 20, "avoidance": False, "cruise_speed_mps": 12.0,
        "output": {"plots": False}, "crash": {"stop_on_crash": True},
        "ssa": {"fixed_wing": {"explain_min_lead_s": min_lead_s}},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 300, "y_m": 0}]},
    }, "test")  # fmt: skip
    renderer = _StandInRenderer(cached_world(cfg.world_path()), cfg.camera.model(), cfg.sky)
    res = Simulation(cfg, vehicle=plane, renderer=renderer).run()
    rec = res.recorder
    (crash,) = rec.events_of("crash")
    assert crash[5].startswith(f"wall (theta_r>theta_max {'yes' if explained else 'no'}")
    assert "first trigger" in crash[5] and "true theta_r" in crash[5]
    assert rec.count("crash_explained") == int(explained)
    assert rec.count("crash_explained_geometric") == int(geometric)
    summary = build_summary(cfg, res)
    assert summary["crashes_explained_by_theta_r"] == int(explained)
    assert summary["crashes_explained_geometric"] == int(geometric)


def test_raise_min_lead_makes_each_detection_a_climb():
    cfg = FixedWingConfig(threshold_counts=100, raise_mode="to_aircraft_height", raise_min_lead_m=10.0,
                          raise_lead_max_m=20.0)  # fmt: skip
    pol = FixedWingPolicy(cfg)
    assert pol.update(300, 0, 0.0, 0.0, 0.0, 20.0) == (30.0, True)  # one frame: 10 m above the aircraft
    z = 30.0
    for _ in range(40):  # a long detection accumulates 0.5 m per frame up to the cap
        z, _ = pol.update(300, 0, 0.0, 0.0, z, 20.0)
    assert z == pytest.approx(40.0)
    assert pol.update(0, 0, 0.0, 0.0, 12.0, 20.0) == (12.0, False)  # nothing seen: unchanged
    with pytest.raises(ValueError, match="raise_min_lead_m"):
        FixedWingConfig(raise_min_lead_m=30.0, raise_lead_max_m=20.0)


def test_attitude_settle_after_a_bank():
    """The first frames after a roll-out still carry the ground seen banked: wait attitude_settle_s."""
    pol = FixedWingPolicy(FixedWingConfig(threshold_counts=100, attitude_settle_s=1.0))
    dt = 1 / 30
    assert pol.update(300, 0, 0.0, 0.0, 0.0, 10.0, dt)[1]  # starts settled
    assert not pol.update(300, 0, 25 * DEG, 0.0, 0.0, 10.0, dt)[1]  # banked
    raised = [pol.update(300, 0, 0.0, 0.0, 0.0, 10.0, dt)[1] for _ in range(31)]
    assert raised == [False] * 29 + [True, True]  # level again: raising after 30 frames = 1 s
    assert FixedWingPolicy(FixedWingConfig(threshold_counts=100, attitude_settle_s=1.0)).update(
        300, 0, 0.0, 0.0, 0.0, 10.0
    )[1]  # without dt_s no settle time is applied


def test_flat_world_ground_above_the_level_line():
    """Nose down, the true horizon lies above the level line: the ground between them per bin is the
    level capacity less the capacity at that attitude; level or nose up there is none."""
    from ssa_sim.policies.adc_link import LevelHorizonGround

    cfg = SsaConfig(use_state=False, bin_mode="body", filter_tau_s=0.0)
    binner = HorizonBinner.from_config(CAM, cfg)
    sky = binner.flat_world_sky(0.0, 0.0)
    assert sky[: H // 2].all() and not sky[H // 2 :].any()
    ground = LevelHorizonGround(binner, cfg)
    assert ground.update(0.0, 0.0, 1 / 30) == 0.0
    assert ground.update(2 * DEG, 6 * DEG, 1 / 30) == 0.0  # nose up: the true horizon is below the line
    fill = binner.capacity(0, 0) - binner.capacity(2 * DEG, -3 * DEG)
    assert fill.min() > 0
    assert ground.update(2 * DEG, -3 * DEG, 1 / 30) == pytest.approx(fill.max())
    centre = LevelHorizonGround(
        binner, cfg.model_copy(update={"fixed_wing": FixedWingConfig(sb_source="centre")})
    )
    assert centre.update(2 * DEG, -3 * DEG, 1 / 30) == pytest.approx(
        fill[list(cfg.centre_bins_resolved)].max()
    )


@pytest.mark.parametrize("roll_deg, pitch_deg", [(3.0, -2.0), (-4.5, 0.5), (0.0, -4.0)])
def test_attitude_compensation_drops_ground_and_keeps_an_obstacle(roll_deg, pitch_deg):
    """The no-state camera over open land, banked or nose down within the 5 deg window: the ground above
    its level line crosses the threshold, the compensated channel does not; a tower above the true
    horizon in the middle of the view still does."""
    from ssa_sim.policies.adc_link import LevelHorizonGround

    cfg = SsaConfig(use_state=False, bin_mode="body", filter_tau_s=0.0)
    cam_side = SsaPerception(CAM, cfg)
    link = AdcLink.for_binner(cfg.fixed_wing, cam_side.binner)
    ground = LevelHorizonGround(cam_side.binner, cfg)
    rule = FixedWingPolicy(cfg)
    roll, pitch = roll_deg * DEG, pitch_deg * DEG
    open_land = cam_side.binner.flat_world_sky(roll, pitch)
    raw = link.encode(cam_side.process(open_land, None, roll, pitch, 1 / 30))
    assert rule.triggered(*raw)
    assert not rule.triggered(*ground.compensate(link, raw, roll, pitch, 1 / 30))
    tower = open_land.copy()
    tower[10:, 76:84] = False  # 8 columns from row 10 down: far above any horizon of these attitudes
    raw = link.encode(cam_side.process(tower, None, roll, pitch, 1 / 30))
    assert rule.triggered(*ground.compensate(link, raw, roll, pitch, 1 / 30))


def test_a_copied_ground_model_shares_the_binner_and_not_the_filter():
    """preview() runs the compensation on a copy: the copy must not advance the policy's own filter."""
    import copy

    from ssa_sim.policies.adc_link import LevelHorizonGround

    cfg = SsaConfig(use_state=False, bin_mode="body")
    ground = LevelHorizonGround(HorizonBinner.from_config(CAM, cfg), cfg)
    ground.update(0.0, -3 * DEG, 1 / 30)
    twin = copy.deepcopy(ground)
    assert twin.binner is ground.binner and twin.detector is not ground.detector
    a = twin.update(0.0, -3 * DEG, 1 / 30)
    assert a > ground.detector._bins.max()  # the twin's filter moved on, the original's did not
    assert ground.update(0.0, -3 * DEG, 1 / 30) == a


def test_a_copied_rule_shares_the_aircraft_and_not_the_filter():
    """preview() updates a copy of the rule: the copy must not take the aircraft along (theta_max is one
    of its methods) nor advance the original's alpha filter or counters."""
    import copy

    class Aircraft:
        def theta_max_rad(self, alpha_rad: float) -> float:
            return 0.2 + alpha_rad

        def __deepcopy__(self, memo):
            raise AssertionError("the aircraft was copied")

    rule = FixedWingPolicy(SsaConfig(use_state=False), Aircraft().theta_max_rad)
    rule.filter_alpha(0.05, 1 / 30)
    twin = copy.deepcopy(rule)
    assert twin.theta_max == rule.theta_max
    twin.filter_alpha(0.5, 1 / 30)
    twin.raises += 1
    assert rule.filter_alpha(0.05, 1 / 30) == 0.05 and rule.raises == 0
