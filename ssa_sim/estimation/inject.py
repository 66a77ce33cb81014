"""Error injection on the state estimate (the sensitivity study of issue 14): `estimator.inject`.

    estimator: {inject: {attitude_bias_deg: 2, attitude_noise_deg: 1, attitude_lag_s: 0.2,
                         height_bias_m: 3, height_noise_m: 1}}

Applied to the estimator's output, so the SSA's horizon, the autopilots and the logs all see the
corrupted estimate, as they would a worse estimator's:
- attitude_lag_s: roll and pitch are reported that much late (a pure delay, whole physics ticks);
- attitude_bias_deg: added to roll and pitch (positive: the estimate is nose-up and right-wing-down of
  the truth, so the projected horizon sits too low in the image and ground shows above it);
- attitude_noise_deg: white noise on roll and pitch, independent per physics tick;
- height_bias_m, height_noise_m: the same on the estimated height.
Noise comes from its own seeded stream ("estimator.inject"), drawn only when a noise level is set, so a
zero injection draws nothing and changes nothing. Degrees are converted once, here.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.frames import rad
from ssa_sim.noise import GaussianBlock
from ssa_sim.rng import child_rng


class InjectConfig(StrictModel):
    """Errors added to the estimate. Angles in degrees (YAML-facing), heights in m, times in s."""

    attitude_bias_deg: float = Field(0.0, ge=-45.0, le=45.0)
    attitude_noise_deg: float = Field(0.0, ge=0.0, le=45.0)
    attitude_lag_s: float = Field(0.0, ge=0.0, le=10.0)
    height_bias_m: float = Field(0.0, ge=-1000.0, le=1000.0)
    height_noise_m: float = Field(0.0, ge=0.0, le=1000.0)

    @property
    def active(self) -> bool:
        return any(v != 0.0 for v in self.model_dump().values())


class Injector:
    """Corrupts EstimatedState objects in place, one per physics tick."""

    def __init__(self, cfg: InjectConfig, seed: int, physics_hz: float):
        self.cfg = cfg
        self.bias_rad = rad(cfg.attitude_bias_deg)
        self.noise_rad = rad(cfg.attitude_noise_deg)
        self.lag_ticks = int(round(cfg.attitude_lag_s * float(physics_hz)))
        noisy = cfg.attitude_noise_deg > 0.0 or cfg.height_noise_m > 0.0
        self._gauss = GaussianBlock(child_rng(seed, "estimator.inject"), 3) if noisy else None
        self._hist = np.zeros((self.lag_ticks + 1, 2))
        self._n = 0

    def reset(self) -> None:
        """A new start (or a respawn): the delay line refills from the next estimate."""
        self._n = 0

    def apply(self, est) -> None:
        cfg = self.cfg
        roll, pitch = est.roll_rad, est.pitch_rad
        if self.lag_ticks > 0:
            k = self._hist.shape[0]
            if self._n == 0:
                self._hist[:] = (roll, pitch)  # no history yet: report the first estimate
            self._hist[self._n % k] = (roll, pitch)
            roll, pitch = (float(v) for v in self._hist[(self._n - self.lag_ticks) % k])
        self._n += 1
        n = self._gauss.next() if self._gauss is not None else (0.0, 0.0, 0.0)
        est.roll_rad = roll + self.bias_rad + self.noise_rad * float(n[0])
        est.pitch_rad = pitch + self.bias_rad + self.noise_rad * float(n[1])
        if cfg.height_bias_m != 0.0 or cfg.height_noise_m != 0.0:
            est.position_enu_m[2] += cfg.height_bias_m + cfg.height_noise_m * float(n[2])
        if self.noise_rad > 0.0:  # the estimate's own std grows by the injected noise
            sd = est.attitude_std_rad
            sd[0] = math.hypot(float(sd[0]), self.noise_rad)
            sd[1] = math.hypot(float(sd[1]), self.noise_rad)
