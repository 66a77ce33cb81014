"""Low-pass filtering of the bin sums and the thresholds tau_all / tau_b (paper section 4.1).

The filter is first order with time constant `filter_tau_s`, discretised exactly for a sum held over the
frame interval: y += k (x - y), k = 1 - exp(-dt / tau). It starts from zero after `reset()`, so a step
of height 1 reads 1 - exp(-t / tau) after t seconds. Its lag is what makes the rotorcraft climb a little
beyond the height at which the obstacle sinks below the horizon, so that the body clears it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.perception.bins import BinMeasurement, HorizonBinner
from ssa_sim.perception.config import PerceptionConfig
from ssa_sim.perception.horizon import HorizonLine
from ssa_sim.render.camera import CameraModel


@dataclass(frozen=True)
class Detection:
    """The detector's output for one camera frame. Bin arrays have shape (B,); counts in pixels.

    bins_raw / bins: obstacle pixels per bin, this frame / low-pass filtered.
    s_all_raw / s_all: their sums. s_b_max: max filtered S_b over the centre bins; s_b_max_any: over all.
    uncertainty_sum: summed leaf uncertainty of all pixels above the horizon, this frame (the paper's
        "sum of uncertainties"). obstacle_uncertainty_bins: filtered summed uncertainty of the obstacle
        pixels per bin.
    uncertain_fraction: filtered obstacle uncertainty / filtered obstacle count, the expected fraction of
        misclassified pixels, over the mass that triggers: all bins for the S_all rule, the centre bins
        above tau_b for the centre rule, the smaller of the two when both fire, all bins when neither
        does; 0 when there is no obstacle mass.
    above_all: s_all > tau_all. above_centre: s_b_max > tau_b. above_threshold: either.
    theta_r_rad / theta_r_centre_rad: elevation above the horizon of the highest obstacle pixel (all bins /
        centre bins) this frame; None when there is none.
    horizon: the horizon used. measurement: the raw BinMeasurement (bin geometry, for display).
    """

    bins_raw: np.ndarray
    bins: np.ndarray
    s_all_raw: float
    s_all: float
    s_b_max: float
    s_b_max_any: float
    uncertainty_sum: float
    obstacle_uncertainty_bins: np.ndarray
    uncertain_fraction: float
    above_all: bool
    above_centre: bool
    above_threshold: bool
    theta_r_rad: float | None
    theta_r_centre_rad: float | None
    horizon: HorizonLine
    measurement: BinMeasurement


_BAND_MAX_RAD = math.radians(20.0)  # a diverged estimate must not blank the whole view


def _fraction(unc: float, mass: float) -> float:
    return min(1.0, max(0.0, unc / mass)) if mass > 1e-9 else 0.0


class Detector:
    """Filters BinMeasurements and applies the thresholds of a PerceptionConfig (or the whole `ssa:` block)."""

    def __init__(self, cfg: PerceptionConfig):
        self.cfg = cfg
        self.centre_tuple = tuple(cfg.centre_bins_resolved)
        self.centre = np.array(self.centre_tuple, dtype=np.int64)
        self.reset()

    def reset(self) -> None:
        n = self.cfg.n_bins
        self._bins = np.zeros(n)
        self._obs_unc = np.zeros(n)

    def gain(self, dt_s: float, tau_s: float | None = None) -> float:
        """Filter gain k for a frame interval dt_s (1 = no filtering); tau_s defaults to cfg.filter_tau_s."""
        if dt_s < 0 or not math.isfinite(dt_s):
            raise ValueError(f"dt_s must be a finite, non-negative time step, got {dt_s}")
        tau = self.cfg.filter_tau_s if tau_s is None else tau_s
        return 1.0 if tau <= 0.0 else -math.expm1(-dt_s / tau)

    def update(self, meas: BinMeasurement, dt_s: float) -> Detection:
        """Feed one frame's bins (taken dt_s after the previous one) and return the detection."""
        cfg = self.cfg
        if meas.counts.shape != self._bins.shape:
            raise ValueError(f"measurement has {meas.counts.shape[0]} bins, detector {cfg.n_bins}")
        if meas.centre_bins != self.centre_tuple:  # theta_r_centre would refer to other bins
            raise ValueError(
                f"binner centre bins {meas.centre_bins} differ from the detector's {self.centre_tuple}"
            )
        k = self.gain(dt_s)
        if cfg.filter_rise_tau_s is not None:  # per bin: the rise constant where the count goes up
            k = np.where(meas.counts > self._bins, self.gain(dt_s, cfg.filter_rise_tau_s), k)
        self._bins += k * (meas.counts - self._bins)
        self._obs_unc += k * (meas.obstacle_uncertainty - self._obs_unc)
        bins = self._bins.copy()
        obs_unc = self._obs_unc.copy()
        s_all = float(bins.sum())
        centre_vals = bins[self.centre]
        s_b_max = float(centre_vals.max())
        above_all = s_all > cfg.tau_all_px
        above_centre = s_b_max > cfg.tau_b_px
        # Expected misclassified fraction of each triggering mass; a climb is only as doubtful as its
        # most certain trigger, so the minimum over the rules that fire (all bins when none fires).
        fracs = []
        if above_all or not above_centre:
            fracs.append(_fraction(float(obs_unc.sum()), s_all))
        if above_centre:
            hot = self.centre[centre_vals > cfg.tau_b_px]
            fracs.append(_fraction(float(obs_unc[hot].sum()), float(bins[hot].sum())))
        frac = min(fracs)
        return Detection(
            bins_raw=meas.counts,
            bins=bins,
            s_all_raw=meas.s_all,
            s_all=s_all,
            s_b_max=s_b_max,
            s_b_max_any=float(bins.max()),
            uncertainty_sum=meas.uncertainty_sum,
            obstacle_uncertainty_bins=obs_unc,
            uncertain_fraction=frac,
            above_all=bool(above_all),
            above_centre=bool(above_centre),
            above_threshold=bool(above_all or above_centre),
            theta_r_rad=meas.theta_r_rad,
            theta_r_centre_rad=meas.theta_r_centre_rad,
            horizon=meas.horizon,
            measurement=meas,
        )


class SsaPerception:
    """Binner + detector with the state/no-state choice of the config: the whole camera-side pipeline.

    process(sky_mask, uncertainty, est_roll, est_pitch, dt_s, attitude_std_rad): with cfg.use_state the
    horizon comes from the estimated attitude, otherwise from (0, 0); the horizon band widens with the
    estimate's roll/pitch 1-sigma (attitude_std_rad) by cfg.horizon_band_sigmas.
    """

    def __init__(self, camera: CameraModel, cfg: PerceptionConfig):
        self.cfg = cfg
        self.binner = HorizonBinner.from_config(camera, cfg)
        self.detector = Detector(cfg)

    def reset(self) -> None:
        self.detector.reset()

    def process(
        self,
        sky_mask: np.ndarray,
        uncertainty: np.ndarray | None,
        est_roll_rad: float,
        est_pitch_rad: float,
        dt_s: float,
        attitude_std_rad: float = 0.0,
    ) -> Detection:
        cfg = self.cfg
        roll, pitch = (est_roll_rad, est_pitch_rad) if cfg.use_state else (0.0, 0.0)
        band = cfg.horizon_band_rad
        if cfg.use_state and cfg.horizon_band_sigmas > 0.0:  # as wide as the attitude uncertainty
            band += cfg.horizon_band_sigmas * attitude_std_rad
        meas = self.binner.measure(sky_mask, uncertainty, roll, pitch, min(band, _BAND_MAX_RAD))
        return self.detector.update(meas, dt_s)
