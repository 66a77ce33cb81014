"""The sensor suite: every sensor of the vehicle behind one `step(tick, true_state)` call.

Each sensor declares its rate, latency and noise (`SensorDecl`, as dm_control's observables declare
update_interval, delay and corruptor); the suite checks every declaration once, at construction, with
the one rate helper (ssa_sim.rates): a rate must divide the physics rate, a latency must be a whole
number of ticks. The GPS keeps a ring buffer of the true position and velocity so a fix reports the
state of `latency_s` earlier.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.rates import delay_ticks, ticks_per
from ssa_sim.sensors.gps import Gps, GpsConfig, GpsFix
from ssa_sim.sensors.imu import AccelConfig, Accelerometer, Gyro, GyroConfig
from ssa_sim.sensors.infrared import Infrared, InfraredConfig
from ssa_sim.sensors.pitot import Pitot, PitotConfig
from ssa_sim.state import VehicleState


class SensorsConfig(StrictModel):
    """All sensor rates, noise levels and biases. `noise_scale` multiplies every noise and bias std
    (not rates, latency or contrast levels); sweeps vary it."""

    gyro: GyroConfig = GyroConfig()
    accel: AccelConfig = AccelConfig()
    ir: InfraredConfig = InfraredConfig()
    gps: GpsConfig = GpsConfig()
    pitot: PitotConfig = PitotConfig()  # off by default (the paper's EasyStar had none)
    noise_scale: float = Field(1.0, ge=0)


@dataclass(frozen=True)
class SensorDecl:
    """A sensor's declaration: rate (None = every physics tick), latency, and its noise levels (std, scaled)."""

    name: str
    rate_hz: float | None
    latency_s: float
    noise: dict[str, float] = field(default_factory=dict)


def declarations(cfg: SensorsConfig) -> tuple[SensorDecl, ...]:
    """What each sensor of the suite declares."""
    s = cfg.noise_scale
    g, a, ir, gps = cfg.gyro, cfg.accel, cfg.ir, cfg.gps
    pitot = (SensorDecl("pitot", cfg.pitot.rate_hz, 0.0, {"noise_std_pa": s * cfg.pitot.noise_std_pa,
                                                          "offset_std_pa": s * cfg.pitot.offset_std_pa}),)  # fmt: skip
    return (
        SensorDecl("gyro", None, 0.0, {"noise_std_radps": s * g.noise_std_radps, "bias_std_radps": s * g.bias_std_radps}),
        SensorDecl("accel", None, 0.0, {"noise_std_mps2": s * a.noise_std_mps2, "bias_std_mps2": s * a.bias_std_mps2}),
        SensorDecl("ir", ir.rate_hz, 0.0, {"noise_std_counts": s * ir.noise_std_counts}),
        SensorDecl("gps", gps.rate_hz, gps.latency_s,
                   {"position_std_horizontal_m": s * gps.position_std_horizontal_m,
                    "position_std_vertical_m": s * gps.position_std_vertical_m,
                    "velocity_std_horizontal_mps": s * gps.velocity_std_horizontal_mps}),
    ) + (pitot if cfg.pitot.enabled else ())  # fmt: skip


@dataclass(slots=True)
class Measurements:
    """What the sensors report on one physics tick.

    gyro: (3,) rad/s body rates (FRD); accel: (3,) m/s^2 specific force (FRD); both every tick.
    ir: (3,) counts [ir_roll, ir_pitch, ir_top], or None on ticks without an IR sample.
    gps: a GpsFix, or None on ticks without a fix.
    airspeed: pitot airspeed m/s, or None (no pitot, or a tick without a sample).
    """

    tick: int
    time_s: float
    gyro: np.ndarray
    accel: np.ndarray
    ir: np.ndarray | None
    gps: GpsFix | None
    airspeed: float | None = None


class SensorSuite:
    """Gyros, accelerometers, IR thermopiles, GPS (and a pitot if enabled), each with its own seeded
    generator."""

    def __init__(self, cfg: SensorsConfig, seed: int, physics_hz: float, source: str = "sensors"):
        self.cfg = cfg
        self.physics_hz = float(physics_hz)
        self.dt_s = 1.0 / self.physics_hz
        self.decls = {d.name: d for d in declarations(cfg)}
        self.every = {n: 1 if d.rate_hz is None else ticks_per(d.rate_hz, physics_hz, f"{n}.rate_hz", source)
                      for n, d in self.decls.items()}  # fmt: skip
        self.delay = {
            n: delay_ticks(d.latency_s, physics_hz, f"{n}.latency_s", source) for n, d in self.decls.items()
        }
        self.ir_every, self.gps_every, self.gps_delay = self.every["ir"], self.every["gps"], self.delay["gps"]
        s = cfg.noise_scale
        self.gyro = Gyro(cfg.gyro, seed, self.dt_s, s)
        self.accel = Accelerometer(cfg.accel, seed, self.dt_s, s)
        self.ir = Infrared(cfg.ir, seed, s)
        self.gps = Gps(cfg.gps, seed, s)
        self.pitot = Pitot(cfg.pitot, seed, s) if cfg.pitot.enabled else None
        self.pitot_every = self.every.get("pitot", 0)
        # ring buffer of true [position, velocity] for the GPS latency
        self._hist = np.zeros((self.gps_delay + 1, 6))
        self._next_tick = 0

    def relocate(self, true_state: VehicleState) -> None:
        """The vehicle was moved (a respawn after a crash): forget the buffered true positions, so the
        next GPS fixes do not report where it was before the move. Noise streams are left as they are."""
        self._hist[:, :3] = true_state.position_enu_m
        self._hist[:, 3:] = true_state.velocity_enu_mps

    def step(self, tick: int, true_state: VehicleState) -> Measurements:
        """Sample the sensors at `tick` (consecutive from 0) for the true state at that tick."""
        if tick != self._next_tick:
            raise ValueError(f"SensorSuite.step expects tick {self._next_tick}, got {tick}")
        self._next_tick = tick + 1
        slot = tick % self._hist.shape[0]
        row = self._hist[slot]
        row[:3] = true_state.position_enu_m
        row[3:] = true_state.velocity_enu_mps
        time_s = tick * self.dt_s
        gyro = self.gyro.sample(true_state.body_rates_radps)
        accel = self.accel.sample(true_state.specific_force_body_mps2)
        ir = self.ir.sample(true_state.roll_rad, true_state.pitch_rad) if tick % self.ir_every == 0 else None
        gps = None
        if tick % self.gps_every == 0 and tick >= self.gps_delay:
            # the slot written gps_delay ticks ago is the next one to be overwritten
            old = self._hist[(tick - self.gps_delay) % self._hist.shape[0]]
            gps = self.gps.sample(old[:3], old[3:], time_s - self.gps_delay * self.dt_s)
        if self.pitot is not None and tick % self.pitot_every == 0:
            return Measurements(
                tick, time_s, gyro, accel, ir, gps, self.pitot.sample(true_state.airspeed_mps)
            )
        return Measurements(tick, time_s, gyro, accel, ir, gps)
