"""Loop logic with small stand-ins for the vehicle and the renderer (the real pieces are exercised by
tests/smoke/): rates, crash record + respawn, stop_on_crash, climbs and mission completion."""

import math
from dataclasses import dataclass

import numpy as np
import pytest
import yaml

from ssa_sim.errors import ConfigError
from ssa_sim.frames import forward_enu
from ssa_sim.rates import ticks_per
from ssa_sim.sim.experiment import experiment_from_dict
from ssa_sim.sim.parts import cached_world
from ssa_sim.state import VehicleState


class StandInVehicle:
    """Level, kinematic: flies at cmd.speed to the target, holds target z at 3 m/s or climbs at cmd rate."""

    physics_hz = 120.0
    body_radius_m = 0.5

    def __init__(self, *a, **k):
        self.state = VehicleState()

    climb_rate_max_mps = 2.5
    min_speed_mps = 0.0

    def initial_state(self, position_enu, yaw_rad, speed_mps):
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
        d = cmd.target_enu_m[:2] - s.position_enu_m[:2]
        dist = float(np.hypot(*d))
        yaw = math.atan2(d[0], d[1]) if dist > 1e-6 else s.yaw_rad
        vz = (
            cmd.climb_rate_mps
            if cmd.climb_rate_mps is not None
            else float(np.clip(cmd.target_enu_m[2] - s.position_enu_m[2], -3, 3))
        )
        v = np.append(min(cmd.speed_mps, dist / dt) * forward_enu(yaw)[:2], vz)
        s.position_enu_m = s.position_enu_m + v * dt
        s.velocity_enu_mps, s.yaw_rad, s.time_s = v, yaw, s.time_s + dt
        self.state = s
        return s


@dataclass
class StandInFrame:
    rgb: np.ndarray
    sky_mask: np.ndarray
    depth_m: np.ndarray


class StandInRenderer:
    """Obstacle pixels in the top half's middle columns when something within 60 m ahead is higher than
    the camera (a crude oracle, enough to exercise the loop)."""

    def __init__(self, world, camera, sky):
        self.world, self.camera = world, camera

    def render(self, p, roll, pitch, yaw):
        h, w = self.camera.height, self.camera.width
        sky = np.ones((h, w), bool)
        f = forward_enu(yaw)
        if any(self.world.top_height_m(p[0] + d * f[0], p[1] + d * f[1], 3.0) > p[2] for d in (10, 30, 60)):
            sky[20 : h // 2, w // 2 - 16 : w // 2 + 16] = False
        return StandInFrame(np.zeros((h, w, 3), np.uint8), sky, np.full((h, w), np.inf))


def Simulation(cfg):  # noqa: N802 - the loop with the stand-ins passed in as its parts
    from ssa_sim.sim.core import Simulation as Core

    return Core(
        cfg,
        vehicle=StandInVehicle(),
        renderer=StandInRenderer(cached_world(cfg.world_path()), cfg.camera.model(), cfg.sky),
    )


@pytest.fixture
def make_cfg(tmp_path):
    world = tmp_path / "wall.yaml"
    world.write_text(
        yaml.safe_dump(
            {"name": "wall", "boxes": [{"name": "wall", "x": 150, "y": 0, "w": 10, "d": 60, "height": 25}]}
        )
    )

    def make(*overrides, **extra):
        data = {
            "name": "t",
            "world": str(world),
            "vehicle": "helicopter",
            "segmenter": "ground_truth",
            "duration_s": 40,
            "output": {"plots": False},
            "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 300, "y_m": 0}]},
            **extra,
        }
        return experiment_from_dict(data, "test", overrides)

    return make


def test_rates_must_divide():
    assert ticks_per(30, 120, "x") == 4
    with pytest.raises(ConfigError, match="must divide"):
        ticks_per(25, 120, "rates.camera_hz")


def test_camera_rate_checked_at_construction(make_cfg):
    with pytest.raises(ConfigError) as e:
        Simulation(make_cfg("rates.camera_hz=25"))
    assert e.value.field == "rates.camera_hz"


def test_no_avoidance_crash_respawn_and_count(make_cfg):
    res = Simulation(make_cfg("avoidance=false")).run()
    crashes = res.recorder.events_of("crash")
    assert len(crashes) == 1 and crashes[0][5] == "wall"
    assert 140 <= crashes[0][2] <= 146  # the wall's west face minus the body radius
    assert res.recorder.count("respawn") == 1
    traj = res.recorder.trajectory()
    assert traj["z_m"].max() >= 25 + 5  # put back above the wall, margin 5 m
    assert res.recorder.count("climb_start") == 0
    assert res.waypoints_reached == 2 and res.completed and res.stop_reason == "completed"


def test_stop_on_crash(make_cfg):
    res = Simulation(make_cfg("avoidance=false", "crash.stop_on_crash=true")).run()
    assert res.stop_reason == "crash" and res.recorder.count("crash") == 1
    assert res.sim_time_s == pytest.approx(res.recorder.events_of("crash")[0][0])


def test_climb_over_wall(make_cfg):
    res = Simulation(make_cfg("ssa.tau_b_px=100")).run()
    rec = res.recorder
    assert rec.count("crash") == 0
    assert rec.count("climb_start") >= 1 and rec.count("climb_stop") >= 1
    traj = rec.trajectory()
    assert traj["z_m"].max() > 25.0
    # logged at 10 Hz on the integer tick counter
    np.testing.assert_allclose(np.diff(traj["time_s"][:-1]), 0.1, atol=1e-9)
    assert res.camera_frames == pytest.approx(res.sim_time_s * 30, abs=1)


def test_respawn_clears_a_taller_neighbour(make_cfg, tmp_path):
    """A crash into a low wall with a taller tower 15 m behind it: the respawn height clears the tower
    (crash.respawn_clear_radius_m, default 30 m), so the crash is counted once; with radius 0 the vehicle
    is put just above the wall and flies into the tower."""
    world = tmp_path / "wall_and_tower.yaml"
    world.write_text(
        yaml.safe_dump(
            {
                "name": "wall_and_tower",
                "boxes": [
                    {"name": "wall", "x": 150, "y": 0, "w": 10, "d": 60, "height": 25},
                    {"name": "tower", "x": 170, "y": 0, "w": 10, "d": 10, "height": 40},
                ],
            }
        )
    )
    res = Simulation(make_cfg("avoidance=false", world=str(world))).run()
    respawns = res.recorder.events_of("respawn")
    assert res.recorder.count("crash") == 1 and len(respawns) == 1
    assert respawns[0][4] >= 40 + 5  # z of the respawn: above the tower, margin 5 m
    res = Simulation(make_cfg("avoidance=false", "crash.respawn_clear_radius_m=0", world=str(world))).run()
    crashes = res.recorder.events_of("crash")
    assert [c[5] for c in crashes] == ["wall", "tower"]
