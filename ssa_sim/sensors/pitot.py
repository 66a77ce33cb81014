"""A pitot-static airspeed sensor (differential pressure), for the fixed wing flying in wind.

Model: the sensor measures the dynamic pressure q = rho V^2 / 2 of the TRUE airspeed V (JSBSim's vt),
plus a zero offset drawn once per run and white noise, both in pascal; the airspeed reported is
sqrt(2 max(q_meas, 0) / rho). Noise in pressure makes the airspeed noisier at low speed, as on a real
pitot. Defaults: an MS4525DO-class digital sensor (1 psi range, 14-bit: ~0.8 Pa resolution; noise
~1.5 Pa RMS after its internal filter; a zero offset of a few Pa after the on-ground zeroing), 40 Hz
(a divisor of the 120 Hz physics; Paparazzi's airspeed_ets / ms45xx modules run at 10-100 Hz). At the
EasyStar's 12 m/s that is ~0.1 m/s of noise and ~0.14 m/s of offset.

Disabled by default: the paper's EasyStar had none, and its table is flown in still air on |GPS
velocity|. Enable it (sensors.pitot.enabled: true) for runs in wind; the autopilot then flies it.
"""

from __future__ import annotations

import math

from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.noise import GaussianBlock
from ssa_sim.rng import child_rng

RHO_SEA_LEVEL = 1.225  # kg/m^3; the sensor's calibration density (the runs fly within 300 m of sea level)


class PitotConfig(StrictModel):
    """Differential-pressure airspeed sensor; pressures in Pa."""

    enabled: bool = False
    rate_hz: float = Field(40.0, gt=0)
    noise_std_pa: float = Field(1.5, ge=0)
    offset_std_pa: float = Field(2.0, ge=0)


class Pitot:
    """Samples the indicated airspeed (m/s) of a true airspeed."""

    def __init__(self, cfg: PitotConfig, seed: int, noise_scale: float = 1.0):
        rng = child_rng(seed, "sensors.pitot")
        self._noise_std = cfg.noise_std_pa * noise_scale
        self.offset_pa = float(rng.standard_normal()) * cfg.offset_std_pa * noise_scale  # drawn first
        self._white = GaussianBlock(rng, 1)

    def sample(self, true_airspeed_mps: float) -> float:
        q = 0.5 * RHO_SEA_LEVEL * true_airspeed_mps * true_airspeed_mps
        q += self.offset_pa + float(self._white.next()[0]) * self._noise_std
        return math.sqrt(2.0 * max(q, 0.0) / RHO_SEA_LEVEL)
