"""A u-blox-like GPS receiver: 4 Hz fixes of position and velocity, 0.2 s old, with a slow bias.

Defaults and where they come from:
- 4 Hz: the paper's simulated "UBlox 4 Hz GPS component" (section 5.1); also NPS_GPS_DT = 1/4.
- latency 0.2 s (a fix reports the state of 0.2 s earlier): Paparazzi's NPS uses 0.25 s for a
  u-blox (`nps_sensors_params_booz2_a1.h`, BSM_GPS_POS_LATENCY); 0.2 s is the brief's figure.
- position white noise 2 m horizontal, 4 m vertical: u-blox 4/5-class accuracy (~2.5 m CEP
  horizontal), with "a larger uncertainty of the height with respect to the North-East location" as the
  paper states.
- velocity white noise 0.5 m/s: u-blox-class speed accuracy ~0.1-0.5 m/s, taken at the pessimistic end.
- position bias 1 m horizontal, 2 m vertical, correlation time 120 s: assumed, the slowly varying
  error of a real fix (satellite geometry, atmosphere), a Gauss-Markov process; Paparazzi's NPS uses a
  random walk with 1e-3 m steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.noise import GaussianBlock, GaussMarkovBlock
from ssa_sim.rng import child_rng


class GpsConfig(StrictModel):
    """GPS receiver. Standard deviations in m and m/s, ENU."""

    rate_hz: float = Field(4.0, gt=0)
    latency_s: float = Field(0.2, ge=0)
    position_std_horizontal_m: float = Field(2.0, ge=0)
    position_std_vertical_m: float = Field(4.0, ge=0)
    velocity_std_horizontal_mps: float = Field(0.5, ge=0)
    velocity_std_vertical_mps: float = Field(0.5, ge=0)
    bias_std_horizontal_m: float = Field(1.0, ge=0)
    bias_std_vertical_m: float = Field(2.0, ge=0)
    bias_tau_s: float = Field(120.0, gt=0)


@dataclass(slots=True)
class GpsFix:
    """One GPS solution: ENU position (3,) m and velocity (3,) m/s valid at `valid_time_s`."""

    position_enu_m: np.ndarray
    velocity_enu_mps: np.ndarray
    valid_time_s: float


class Gps:
    """Samples (noisy, biased) fixes of a position/velocity history it is fed every tick."""

    def __init__(self, cfg: GpsConfig, seed: int, noise_scale: float = 1.0):
        s = noise_scale
        self._std = (
            np.array(
                [
                    cfg.position_std_horizontal_m,
                    cfg.position_std_horizontal_m,
                    cfg.position_std_vertical_m,
                    cfg.velocity_std_horizontal_mps,
                    cfg.velocity_std_horizontal_mps,
                    cfg.velocity_std_vertical_mps,
                ]
            )
            * s
        )
        bias_std = (
            np.array([cfg.bias_std_horizontal_m, cfg.bias_std_horizontal_m, cfg.bias_std_vertical_m]) * s
        )
        self._white = GaussianBlock(child_rng(seed, "sensors.gps"), 6, rows=256)
        # The bias advances once per fix.
        self._bias = GaussMarkovBlock(
            child_rng(seed, "sensors.gps.bias"), 3, bias_std, cfg.bias_tau_s, 1.0 / cfg.rate_hz, rows=256
        )
        self._bias_blk = np.empty((0, 3))
        self._j = 0
        self.bias_m = np.zeros(3)

    def sample(self, position_enu_m: np.ndarray, velocity_enu_mps: np.ndarray, valid_time_s: float) -> GpsFix:
        """A fix of the (already delayed) true position and velocity."""
        if self._j >= self._bias_blk.shape[0]:
            self._bias_blk = self._bias.next_block()
            self._j = 0
        self.bias_m = self._bias_blk[self._j]
        self._j += 1
        n = self._white.next() * self._std
        return GpsFix(position_enu_m + self.bias_m + n[:3], velocity_enu_mps + n[3:], valid_time_s)
