"""Settings of the SSA perception (paper section 4.1): bins, horizon, low-pass filter, thresholds.

These are the perception fields of an experiment's `ssa:` block (ssa_sim.policies.config.SsaConfig
adds the policy's). Pixel counts are in pixels of the camera image (160x120 by default). The thresholds
have no values in the paper; the defaults are starting points to be tuned in the loop.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ssa_sim.config import StrictModel


def default_centre_bins(n_bins: int) -> tuple[int, ...]:
    """The bins around the flight direction: the two middle bins for even B, the three middle for odd B
    (B = 1: the only bin)."""
    if n_bins <= 2:
        return tuple(range(n_bins))
    mid = n_bins // 2
    return (mid - 1, mid) if n_bins % 2 == 0 else (mid - 1, mid, mid + 1)


class PerceptionConfig(StrictModel):
    """Bins, horizon projection, filter and thresholds: what SsaPerception reads."""

    n_bins: int = Field(10, ge=1, le=1000)
    # earth: bins orthogonal to the projected horizon (relative yaw in a plane parallel to the ground);
    # body: vertical image columns above the horizon (relative yaw in the body frame).
    bin_mode: Literal["earth", "body"] = "earth"
    # False = the no-state condition: the horizon is projected at pitch = roll = 0, and the rotorcraft
    # only climbs while the autopilot's |pitch|, |roll| are below no_state_gate_deg.
    use_state: bool = True
    filter_tau_s: float = Field(0.3, ge=0.0)  # first-order low-pass time constant of the bin sums; 0 = off
    # Time constant while a bin's count RISES (None = filter_tau_s, the paper's symmetric filter). A short
    # rise with the slower fall keeps the climb's overshoot (the margin for the body) without the
    # detection delay the paper notes ("detecting an obstacle slightly later").
    filter_rise_tau_s: float | None = Field(None, ge=0.0)
    tau_all_px: float = Field(300.0, gt=0.0)  # threshold on the (filtered) S_all
    tau_b_px: float = Field(30.0, gt=0.0)  # threshold on each (filtered) centre bin S_b
    centre_bins: tuple[int, ...] | None = None  # None: default_centre_bins(n_bins)
    # Horizon band: a pixel counts as above the horizon only if its ray rises more than horizon_band_deg
    # + horizon_band_sigmas x the estimate's roll/pitch 1-sigma above the projected horizon (with state;
    # without, the fixed part only). The segmenter takes the row at the horizon for non-sky and the
    # attitude estimate is off by its sigma, so over open ground a band at the horizon is false obstacle
    # (docs/defaults.md). 0, 0 = the paper (every pixel above the line counts).
    horizon_band_deg: float = Field(0.0, ge=0.0, le=10.0)
    horizon_band_sigmas: float = Field(0.0, ge=0.0, le=10.0)

    @model_validator(mode="after")
    def _check_centre_bins(self) -> PerceptionConfig:
        if self.centre_bins is not None:
            cb = self.centre_bins
            if not cb:
                raise ValueError("centre_bins must list at least one bin")
            if len(set(cb)) != len(cb):
                raise ValueError("centre_bins must not repeat a bin")
            bad = [b for b in cb if not 0 <= b < self.n_bins]
            if bad:
                raise ValueError(f"centre_bins {bad} outside 0..{self.n_bins - 1}")
        return self

    @property
    def centre_bins_resolved(self) -> tuple[int, ...]:
        return self.centre_bins if self.centre_bins is not None else default_centre_bins(self.n_bins)

    @property
    def horizon_band_rad(self) -> float:
        return math.radians(self.horizon_band_deg)
