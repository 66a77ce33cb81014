"""Rate gyros and accelerometers: white noise plus a Gauss-Markov bias, sampled every physics tick.

Defaults and where they come from:
- Gyro bias drift 0.5 deg/s with a 5 s correlation time: Paparazzi's NPS simulator
  (`conf/simulator/nps/nps_sensors_params_booz2_a1.h`: NPS_GYRO_BIAS_RANDOM_WALK_STD_DEV 0.5 deg/s,
  updated with thau = 5 s). We use it as the *stationary* std of an exactly discretised Gauss-Markov
  process (rate independent); Paparazzi's Euler update gives a smaller effective drift, so ours is the
  harsher, documented reading. The bias starts from its stationary distribution (Paparazzi's initial
  biases are 1-2 deg/s), so every run begins with a different, unknown gyro offset.
- Gyro white noise 0.5 deg/s per sample: assumed, an ADXRS-class MEMS gyro (noise density
  ~0.1 deg/s/sqrt(Hz) over a ~50 Hz bandwidth); Paparazzi's NPS uses 0.
- Accelerometer white noise 0.2 m/s^2 per sample: inside Paparazzi's simulator range (0.05 m/s^2 in
  `nps_sensors_params_default.h`, up to 0.5 m/s^2 in other airframes).
- Accelerometer bias 0.05 m/s^2 with a 100 s correlation time: assumed (Paparazzi's NPS uses 0).
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.noise import GaussianBlock, GaussMarkovBlock
from ssa_sim.rng import child_rng

_DEG = math.pi / 180.0


class GyroConfig(StrictModel):
    """Rate gyro triad (body p, q, r). All standard deviations in rad/s."""

    noise_std_radps: float = Field(0.5 * _DEG, ge=0)
    bias_std_radps: float = Field(0.5 * _DEG, ge=0)
    bias_tau_s: float = Field(5.0, gt=0)


class AccelConfig(StrictModel):
    """Accelerometer triad (body FRD specific force). Standard deviations in m/s^2."""

    noise_std_mps2: float = Field(0.2, ge=0)
    bias_std_mps2: float = Field(0.05, ge=0)
    bias_tau_s: float = Field(100.0, gt=0)


class _TriadSensor:
    """Shared machinery: true value + Gauss-Markov bias + white noise, one sample per physics tick."""

    def __init__(
        self, noise_std: float, bias_std: float, bias_tau_s: float, rng: np.random.Generator, dt_s: float
    ):
        self._noise_std = noise_std
        self._white = GaussianBlock(rng, 3)
        self._bias = GaussMarkovBlock(rng, 3, bias_std, bias_tau_s, dt_s)
        self._err = np.empty((0, 3))  # bias + white noise, precomputed per block
        self._bias_blk = np.empty((0, 3))
        self._i = 0

    def _refill(self) -> None:
        self._bias_blk = self._bias.next_block()
        white = self._white.block() * self._noise_std
        self._err = self._bias_blk + white
        self._i = 0

    def sample(self, true_value: np.ndarray) -> np.ndarray:
        """One (3,) measurement of `true_value` (3,)."""
        if self._i >= self._err.shape[0]:
            self._refill()
        out = true_value + self._err[self._i]
        self._i += 1
        return out

    @property
    def bias(self) -> np.ndarray:
        """The bias of the last sample (truth, for analysis and tests only)."""
        return self._bias_blk[self._i - 1].copy() if self._i > 0 else np.zeros(3)


class Gyro(_TriadSensor):
    """Body-rate gyros reading VehicleState.body_rates_radps (rad/s, FRD)."""

    def __init__(self, cfg: GyroConfig, seed: int, dt_s: float, noise_scale: float = 1.0):
        super().__init__(
            cfg.noise_std_radps * noise_scale,
            cfg.bias_std_radps * noise_scale,
            cfg.bias_tau_s,
            child_rng(seed, "sensors.gyro"),
            dt_s,
        )


class Accelerometer(_TriadSensor):
    """Accelerometers reading VehicleState.specific_force_body_mps2 (m/s^2, FRD; -g on z when level)."""

    def __init__(self, cfg: AccelConfig, seed: int, dt_s: float, noise_scale: float = 1.0):
        super().__init__(
            cfg.noise_std_mps2 * noise_scale,
            cfg.bias_std_mps2 * noise_scale,
            cfg.bias_tau_s,
            child_rng(seed, "sensors.accel"),
            dt_s,
        )
