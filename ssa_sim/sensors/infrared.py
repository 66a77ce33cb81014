"""IR thermopile attitude sensors as in Paparazzi: roll, pitch and top pairs.

Model (Paparazzi `sw/airborne/arch/sim/jsbsim_ir.c`), with phi_s = phi + roll neutral and
theta_s = theta + pitch neutral:

    ir_roll  = sin(phi_s) * C
    ir_pitch = sin(theta_s) * C
    ir_top   = cos(phi_s) * cos(theta_s) * C

Paparazzi simulates this without noise and with a constant contrast C = 150. We go beyond it:
- white sensor noise on each channel (counts),
- neutral offsets: a mounting misalignment of the roll and pitch pairs (rad, drawn once per run, like
  Paparazzi's JSBSIM_IR_ROLL_NEUTRAL) and an ADC neutral error per channel (counts),
- a sky/ground contrast C that depends on the sky preset and varies slowly (clouds passing): C(t) =
  C_preset * (1 + delta(t)), delta a Gauss-Markov process with a per-preset std.

Contrast table (counts; `SKY_CONTRAST`): clear 150 is Paparazzi's simulator value; the others are
assumptions following the known behaviour of thermopile horizon sensing (a cloud deck radiates nearly
at ground temperature, so the sky/ground temperature difference, and with it C, collapses under
overcast; scattered clouds make it fluctuate; a low sun lowers the contrast and makes it uneven).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.noise import GaussianBlock, GaussMarkovBlock
from ssa_sim.rng import child_rng

_DEG = math.pi / 180.0

SkyPreset = Literal[
    "clear",
    "scattered",
    "overcast",
    "low_sun",
    "hazy",
    "grey_overcast",
    "dark_overcast",
    "dusk",
    "sun_glare",
    "fog_1km",
    "fog_3km",
    "low_clouds",
]

#: preset -> (nominal contrast C in counts, relative std of its slow variation)
SKY_CONTRAST: dict[str, tuple[float, float]] = {
    "clear": (150.0, 0.03),
    "scattered": (120.0, 0.15),
    "overcast": (50.0, 0.10),
    "low_sun": (100.0, 0.10),
    # issue 12 skies, same reasoning: a cloud deck or fog radiates near ground temperature
    "hazy": (120.0, 0.05),
    "grey_overcast": (50.0, 0.10),
    "dark_overcast": (35.0, 0.12),
    "dusk": (80.0, 0.10),
    "sun_glare": (100.0, 0.10),
    "fog_1km": (30.0, 0.10),
    "fog_3km": (60.0, 0.10),
    "low_clouds": (90.0, 0.20),
}

#: C never drops below this fraction of its preset value (the variation is a perturbation)
_MIN_CONTRAST_FRACTION = 0.2


class InfraredConfig(StrictModel):
    """Thermopile pairs. Counts are ADC units on Paparazzi's scale (C = 150 on a clear day)."""

    rate_hz: float = Field(60.0, gt=0)
    sky_preset: SkyPreset = "clear"
    contrast_counts: float | None = Field(None, gt=0, description="override the preset's nominal C")
    contrast_variation_tau_s: float = Field(20.0, gt=0)
    noise_std_counts: float = Field(2.0, ge=0)
    neutral_std_rad: float = Field(0.5 * _DEG, ge=0, description="roll/pitch pair misalignment std")
    offset_std_counts: float = Field(1.0, ge=0, description="ADC neutral error std per channel")
    # Fraction of the sky/ground contrast lost on top of the preset (a cloud deck or fog thickening, the
    # sensitivity study's knob): C = C_preset x (1 - loss). The estimator is not told; its own errors grow.
    contrast_loss: float = Field(0.0, ge=0.0, le=0.95)


def ir_counts(roll: float, pitch: float, contrast: float) -> tuple[float, float, float]:
    """Noise-free (ir_roll, ir_pitch, ir_top) at attitude (roll, pitch) rad and contrast C counts."""
    return (
        math.sin(roll) * contrast,
        math.sin(pitch) * contrast,
        math.cos(roll) * math.cos(pitch) * contrast,
    )


class Infrared:
    """The three thermopile channels, sampled every `ticks_per_sample` physics ticks."""

    def __init__(self, cfg: InfraredConfig, seed: int, noise_scale: float = 1.0):
        rng = child_rng(seed, "sensors.ir")
        nominal, rel_std = SKY_CONTRAST[cfg.sky_preset]
        self.nominal_contrast = cfg.contrast_counts if cfg.contrast_counts is not None else nominal
        if cfg.contrast_loss > 0.0:
            self.nominal_contrast *= 1.0 - cfg.contrast_loss
        s = noise_scale
        self._noise_std = cfg.noise_std_counts * s
        # Constant per-run calibration errors, drawn first so they do not depend on the block size.
        self.neutral_rad = rng.standard_normal(2) * cfg.neutral_std_rad * s
        self.offset_counts = rng.standard_normal(3) * cfg.offset_std_counts * s
        self._white = GaussianBlock(rng, 3)
        self._delta = GaussMarkovBlock(
            child_rng(seed, "sensors.ir.contrast"),
            1,
            rel_std * s,
            cfg.contrast_variation_tau_s,
            1.0 / cfg.rate_hz,
        )
        self._delta_blk = np.empty((0, 1))
        self._j = 0
        self.contrast = self.nominal_contrast

    def _next_delta(self) -> float:
        if self._j >= self._delta_blk.shape[0]:
            self._delta_blk = self._delta.next_block()
            self._j = 0
        d = float(self._delta_blk[self._j, 0])
        self._j += 1
        return d

    def sample(self, roll: float, pitch: float) -> np.ndarray:
        """(3,) counts [ir_roll, ir_pitch, ir_top] at the true attitude."""
        self.contrast = self.nominal_contrast * max(_MIN_CONTRAST_FRACTION, 1.0 + self._next_delta())
        r, p, t = ir_counts(roll + self.neutral_rad[0], pitch + self.neutral_rad[1], self.contrast)
        out = self.offset_counts + self._white.next() * self._noise_std
        out[0] += r
        out[1] += p
        out[2] += t
        return out
