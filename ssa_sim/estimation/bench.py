"""Closed-loop estimator benchmark: a vehicle flies a scripted pattern on its own estimate.

The pattern (`PATTERNS`) is a list of legs, each holding one NavCommand for a while: straight flight,
turns, speed changes (accelerations), climbs and descents and, for the helicopter, the SSA slow-down
to 0.2 m/s with a climb rate. Targets are far away (a direction, not a point to reach) so the leg's
heading is held. Errors are estimate minus truth, sampled every tick after a settling
time. `wind` (a ssa_sim.world.wind.WindConfig) flies the pattern in wind and turbulence; the fixed wing
then carries its pitot (sensors.pitot.enabled), as it must to fly its airspeed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.estimator import Estimator
from ssa_sim.frames import forward_enu
from ssa_sim.sensors.suite import SensorsConfig, SensorSuite
from ssa_sim.state import NavCommand, VehicleState

_D = math.pi / 180.0
FAR_M = 5000.0


@dataclass(frozen=True)
class Leg:
    duration_s: float
    heading_deg: float  # direction of the far target, from north clockwise
    height_m: float
    speed_mps: float
    climb_rate_mps: float | None = None


PATTERNS: dict[str, list[Leg]] = {
    # EasyStar: trim 12 m/s, stall ~5.5 m/s
    "fixed_wing": [
        Leg(20, 0, 50, 12),  # straight and level
        Leg(25, 90, 50, 12),  # right turn
        Leg(20, 90, 50, 15),  # accelerate
        Leg(25, 90, 75, 12),  # decelerate, climb 25 m
        Leg(30, 270, 75, 12),  # 180 deg left-or-right turn
        Leg(25, 200, 50, 10),  # turn, descend 25 m, slow
        Leg(15, 200, 50, 12, climb_rate_mps=2.0),  # SSA-style ascend
    ],
    "helicopter": [
        Leg(10, 0, 20, 0.0),  # hover
        Leg(20, 0, 20, 10),  # accelerate to 10 m/s (pitch forward)
        Leg(20, 90, 20, 10),  # turn right
        Leg(10, 90, 20, 0.2, climb_rate_mps=1.5),  # SSA slow-down and ascend (pitch back)
        Leg(20, 90, 35, 10),  # accelerate again
        Leg(20, 200, 15, 6),  # turn, descend
        Leg(10, 200, 15, 0.0),  # stop and hover
    ],
}


def initial_state(vehicle, kind: str, height_m: float) -> VehicleState:
    pos = np.array([0.0, 0.0, height_m])
    if hasattr(vehicle, "trimmed_state"):
        return vehicle.trimmed_state(pos, 0.0)
    return VehicleState(position_enu_m=pos)


@dataclass
class BenchResult:
    kind: str
    seed: int
    duration_s: float
    roll_rms_deg: float
    pitch_rms_deg: float
    attitude_rms_deg: float
    yaw_rms_deg: float
    height_err_mean_m: float
    height_err_std_m: float
    height_err_rms_m: float
    horiz_err_rms_m: float
    sensors_us_per_tick: float
    estimator_us_per_tick: float


def fly_pattern(
    kind: str,
    seed: int,
    settle_s: float = 5.0,
    vehicle_factory=None,
    sensors_cfg: SensorsConfig | None = None,
    est_cfg: EstimatorConfig | None = None,
    progress=None,
    max_s: float | None = None,
    wind=None,
) -> BenchResult:
    """Fly PATTERNS[kind] once with the real vehicle model, closed loop on the estimate.

    vehicle_factory(kind, seed) -> vehicle (default: vehicles.make_vehicle with the shipped parameter
    files); max_s cuts the pattern short (tests).
    """
    if vehicle_factory is None:
        from ssa_sim.vehicles import make_vehicle

        vehicle = make_vehicle(kind, seed=seed)
    else:
        vehicle = vehicle_factory(kind, seed)
    hz = float(vehicle.physics_hz)
    dt = 1.0 / hz
    legs = PATTERNS[kind]
    start = initial_state(vehicle, kind, legs[0].height_m)
    sensors_cfg = sensors_cfg or SensorsConfig()
    if wind is not None and not wind.calm:
        from ssa_sim.world.wind import attach_wind

        attach_wind(vehicle, wind, seed)
        if kind == "fixed_wing" and not sensors_cfg.pitot.enabled:
            sensors_cfg = sensors_cfg.model_copy(
                update={"pitot": sensors_cfg.pitot.model_copy(update={"enabled": True})}
            )
    state = vehicle.reset(start)
    suite = SensorSuite(sensors_cfg, seed, hz)
    est = Estimator(est_cfg or EstimatorConfig(), hz, seed)
    est.reset(state)
    errs = []
    t_sens = t_est = 0.0
    tick = 0
    end_tick = None if max_s is None else int(round(max_s * hz))
    for leg in legs:
        if end_tick is not None and tick >= end_tick:
            break
        target = start.position_enu_m + FAR_M * forward_enu(leg.heading_deg * _D)
        target[2] = leg.height_m
        cmd = NavCommand(target_enu_m=target, speed_mps=leg.speed_mps, climb_rate_mps=leg.climb_rate_mps)
        for _ in range(int(round(leg.duration_s * hz))):
            if end_tick is not None and tick >= end_tick:
                break
            # CPU time, not wall time: on a loaded machine the wall clock also counts time descheduled
            t0 = time.process_time()
            meas = suite.step(tick, state)
            t1 = time.process_time()
            nav = est.step(meas)
            t2 = time.process_time()
            t_sens += t1 - t0
            t_est += t2 - t1
            if tick * dt >= settle_s:
                errs.append(
                    (
                        nav.roll_rad - state.roll_rad,
                        nav.pitch_rad - state.pitch_rad,
                        (nav.yaw_rad - state.yaw_rad + math.pi) % (2 * math.pi) - math.pi,
                        *(nav.position_enu_m - state.position_enu_m),
                    )
                )
            state = vehicle.step(cmd, nav, dt)
            tick += 1
            if progress is not None and tick % 120 == 0:
                progress.update(120)
    if progress is not None:
        progress.update(tick % 120)
    e = np.array(errs)
    att = np.degrees(e[:, :2])
    h = e[:, 5]
    return BenchResult(
        kind=kind,
        seed=seed,
        duration_s=tick * dt,
        roll_rms_deg=float(np.sqrt(np.mean(att[:, 0] ** 2))),
        pitch_rms_deg=float(np.sqrt(np.mean(att[:, 1] ** 2))),
        attitude_rms_deg=float(np.sqrt(np.mean(att**2))),
        yaw_rms_deg=float(np.degrees(np.sqrt(np.mean(e[:, 2] ** 2)))),
        height_err_mean_m=float(h.mean()),
        height_err_std_m=float(h.std()),
        height_err_rms_m=float(np.sqrt(np.mean(h**2))),
        horiz_err_rms_m=float(np.sqrt(np.mean(e[:, 3] ** 2 + e[:, 4] ** 2))),
        sensors_us_per_tick=t_sens / tick * 1e6,
        estimator_us_per_tick=t_est / tick * 1e6,
    )


def pattern_ticks(kind: str, physics_hz: float) -> int:
    return sum(int(round(leg.duration_s * physics_hz)) for leg in PATTERNS[kind])
