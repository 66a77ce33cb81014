"""The fixed wing's SSA (paper sections 4.3.1 and 5.1): a one-way ADC link and waypoint raising.

Camera side (`AdcLink`): the camera has no state, so it bins with the level horizon (0, 0); it sends
(max S_b, S_all) as two voltages 0..Vref (3.3 V), each scaled by a full scale chosen so that the signal
can never leave the range: by default the number of pixels above the level horizon in the largest bin
(max S_b; 16 x 60 = 960 px for 160x120, B = 10, no tilt) and in all bins (S_all; 9600 px, the top half).
The autopilot samples them with a 10-bit ADC as integers 0..1024 (counts = round(1024 V / Vref)); a
user-set smaller full scale saturates at 1024.

Optionally (`attitude_compensation`) the autopilot subtracts from the max-S_b channel, in counts, the
ground that this camera sees at the autopilot's attitude estimate over flat, open land
(`LevelHorizonGround`): in turbulence that ground, not an obstacle, is what crosses the threshold.

Autopilot side (`FixedWingPolicy`): no slow-down. When the max-S_b channel exceeds the threshold and the
autopilot's roll estimate is within +-attitude_window_deg and its pitch estimate within
[-attitude_window_deg, +pitch_up_window_deg] (the paper's [-5, 5] deg when pitch_up_window_deg = 5 or
None; by default the nose-up side is open to 20 deg, see FixedWingConfig), the next waypoint is raised
by 0.5 m per camera frame (raise_mode "increment"), or first set to the aircraft's height and raised from
there ("to_aircraft_height", the paper's suggestion in 5.2), optionally at least raise_min_lead_m and
at most raise_lead_max_m above the aircraft. `theta_r_exceeded` flags obstacles whose top
is steeper than the aircraft can climb, theta_r > theta_max(alpha) with alpha low-passed
(`filter_alpha`): those cannot be avoided by climbing.
"""

from __future__ import annotations

import copy
import logging
import math
from collections.abc import Callable

import numpy as np

from ssa_sim.ssa.bins import HorizonBinner
from ssa_sim.ssa.config import FixedWingConfig, SsaConfig
from ssa_sim.ssa.detector import Detection, Detector

log = logging.getLogger(__name__)


class AdcLink:
    """Scales pixel sums to volts and quantises them to ADC counts.

    full_scale_sb_px, full_scale_all_px: the pixel values that map to Vref.
    """

    def __init__(self, cfg: FixedWingConfig, full_scale_sb_px: float, full_scale_all_px: float):
        if not (full_scale_sb_px > 0 and full_scale_all_px > 0):
            raise ValueError("ADC full scales must be positive")
        self.cfg = cfg
        self.full_scale_sb_px = float(full_scale_sb_px)
        self.full_scale_all_px = float(full_scale_all_px)

    @classmethod
    def for_binner(cls, cfg: FixedWingConfig, binner: HorizonBinner) -> AdcLink:
        """Full scales from the binner's capacity at the level horizon, unless set in the config."""
        cap = binner.capacity(0.0, 0.0)
        fs_sb = cfg.full_scale_sb_px if cfg.full_scale_sb_px is not None else float(cap.max())
        fs_all = cfg.full_scale_all_px if cfg.full_scale_all_px is not None else float(cap.sum())
        # An empty top half (camera tilted far down) would give 0: keep the scale valid.
        return cls(cfg, max(fs_sb, 1.0), max(fs_all, 1.0))

    def volts(self, value_px: float, full_scale_px: float) -> float:
        if not math.isfinite(value_px):
            raise ValueError(f"ADC input must be finite, got {value_px}")
        return self.cfg.adc_vref_v * min(1.0, max(0.0, value_px / full_scale_px))

    def counts(self, volts: float) -> int:
        """10-bit sample of a voltage: round(max_counts * V / Vref), saturating at 0 and max_counts."""
        c = round(self.cfg.adc_max_counts * volts / self.cfg.adc_vref_v)
        return int(min(self.cfg.adc_max_counts, max(0, c)))

    def encode_values(self, max_sb_px: float, s_all_px: float) -> tuple[int, int]:
        """(max S_b, S_all) in pixels -> (adc_max_sb, adc_s_all) counts."""
        return (
            self.counts(self.volts(max_sb_px, self.full_scale_sb_px)),
            self.counts(self.volts(s_all_px, self.full_scale_all_px)),
        )

    def encode(self, detection: Detection) -> tuple[int, int]:
        """The two channels for a (no-state) detection: its low-pass filtered max S_b (over all or the
        centre bins, per the config) and S_all."""
        sb = detection.s_b_max_any if self.cfg.sb_source == "all" else detection.s_b_max
        return self.encode_values(sb, detection.s_all)

    def encode_ratio(self, value: float, lo: float, hi: float) -> int:
        """A further channel (the envelope policy's theta_r and left/right balance): value in [lo, hi]
        mapped linearly to 0..Vref and sampled like the others."""
        return self.counts(self.cfg.adc_vref_v * min(1.0, max(0.0, (float(value) - lo) / (hi - lo))))

    def decode_ratio(self, counts: int, lo: float, hi: float) -> float:
        return lo + (hi - lo) * float(counts) / self.cfg.adc_max_counts

    def encode_angle(self, angle_rad: float) -> int:
        """An elevation in [-90, 90] deg as counts (0.18 deg per count with 10 bits)."""
        return self.encode_ratio(angle_rad, -math.pi / 2, math.pi / 2)

    def decode_angle(self, counts: int) -> float:
        return self.decode_ratio(counts, -math.pi / 2, math.pi / 2)

    def counts_to_px(self, counts: float, channel: str = "sb") -> float:
        """Pixel value of a count (e.g. to draw the threshold on a pixel plot)."""
        fs = self.full_scale_sb_px if channel == "sb" else self.full_scale_all_px
        return float(counts) / self.cfg.adc_max_counts * fs


class LevelHorizonGround:
    """The autopilot's model of what the level-horizon camera sees of flat, open ground at an attitude:
    the pixels above the level line and below the true horizon, per bin, low-passed with the camera's
    own filter (ssa.fixed_wing.attitude_compensation). No obstacle is in it, so subtracting it from the
    received max-S_b channel leaves what stands above the true horizon.

    binner: the camera's binner (the autopilot knows the camera's geometry). cfg: the SsaConfig.
    """

    def __init__(self, binner: HorizonBinner, cfg: SsaConfig):
        self.binner = binner
        self.detector = Detector(cfg)
        self._centre = cfg.fixed_wing.sb_source == "centre"

    def __deepcopy__(self, memo: dict) -> LevelHorizonGround:
        """A twin with its own filter state; the binner (fixed geometry, never written) is shared."""
        twin = copy.copy(self)
        twin.detector = copy.deepcopy(self.detector, memo)
        return twin

    def update(self, est_roll_rad: float, est_pitch_rad: float, dt_s: float) -> float:
        """One camera frame at the estimated attitude: the expected max S_b (pixels, filtered) over the
        bins the link's max-S_b channel takes."""
        sky = self.binner.flat_world_sky(est_roll_rad, est_pitch_rad)
        det = self.detector.update(self.binner.measure(sky, None, 0.0, 0.0), dt_s)
        return det.s_b_max if self._centre else det.s_b_max_any

    def compensate(self, link: AdcLink, adc: tuple[int, int], est_roll_rad: float, est_pitch_rad: float,
                   dt_s: float) -> tuple[int, int]:  # fmt: skip
        """The received (max S_b, S_all) counts with the expected ground taken off the max-S_b channel
        (in counts, as the autopilot only has counts); S_all is left as received."""
        expected = link.counts(
            link.volts(self.update(est_roll_rad, est_pitch_rad, dt_s), link.full_scale_sb_px)
        )
        return max(0, adc[0] - expected), adc[1]


class FixedWingPolicy:
    """Raises the next waypoint on detections (autopilot side).

    cfg: SsaConfig (its fixed_wing part is used) or FixedWingConfig.
    theta_max: the aircraft's maximal pitch angle, a value in radians or a callable theta_max_rad(alpha);
        only needed for `theta_r_exceeded`.
    """

    def __init__(
        self, cfg: SsaConfig | FixedWingConfig, theta_max: float | Callable[[float], float] | None = None
    ):
        self.cfg: FixedWingConfig = cfg.fixed_wing if isinstance(cfg, SsaConfig) else cfg
        self.theta_max = theta_max
        self.reset()

    def __deepcopy__(self, memo: dict) -> FixedWingPolicy:
        """A twin with its own counters and filter (all scalars); the config and theta_max, a method of
        the aircraft, are shared rather than copying the aircraft."""
        return copy.copy(self)

    def reset(self) -> None:
        self.raises = 0
        self.theta_r_flags = 0
        self._flagging = False
        self._alpha_f: float | None = None
        self._settled_s = math.inf  # time the attitude has been inside the window (starts settled)

    def filter_alpha(self, alpha_rad: float, dt_s: float) -> float:
        """First-order low-pass of the angle of attack (time constant cfg.alpha_filter_tau_s, exact
        discretisation gain 1 - exp(-dt/tau)); the first sample initialises it. Returns the filtered value."""
        a = float(alpha_rad)
        if not math.isfinite(a):
            raise ValueError(f"alpha must be finite, got {alpha_rad}")
        tau = self.cfg.alpha_filter_tau_s
        if self._alpha_f is None or tau == 0.0:
            self._alpha_f = a
        else:
            self._alpha_f += (1.0 - math.exp(-float(dt_s) / tau)) * (a - self._alpha_f)
        return self._alpha_f

    @property
    def alpha_filtered_rad(self) -> float | None:
        return self._alpha_f

    def attitude_ok(self, est_roll_rad: float, est_pitch_rad: float) -> bool:
        """|roll| <= attitude window and -attitude window <= pitch <= pitch-up window (closed)."""
        cfg = self.cfg
        return bool(
            abs(est_roll_rad) <= cfg.attitude_window_rad
            and -cfg.attitude_window_rad <= est_pitch_rad <= cfg.pitch_up_window_rad
        )

    def triggered(self, adc_max_sb: int, adc_s_all: int) -> bool:
        cfg = self.cfg
        hit = adc_max_sb > cfg.threshold_counts
        if cfg.threshold_all_counts is not None:
            hit = hit or adc_s_all > cfg.threshold_all_counts
        return bool(hit)

    def update(
        self,
        adc_max_sb: int,
        adc_s_all: int,
        est_roll_rad: float,
        est_pitch_rad: float,
        waypoint_z_m: float,
        aircraft_z_m: float,
        dt_s: float | None = None,
    ) -> tuple[float, bool]:
        """One camera frame: (new waypoint height, whether it was raised).

        dt_s: the frame interval; with it, raising also waits until the attitude has been inside the
        window for cfg.attitude_settle_s (without it the settle time is not applied)."""
        cfg = self.cfg
        ok = self.attitude_ok(est_roll_rad, est_pitch_rad)
        if dt_s is not None:
            self._settled_s = self._settled_s + float(dt_s) if ok else 0.0
            # the camera's low-passed bin sums still hold the frames taken outside the window (ground
            # seen banked or nose down): not a detection yet
            ok = ok and self._settled_s >= cfg.attitude_settle_s - 1e-9
        if not (self.triggered(adc_max_sb, adc_s_all) and ok):
            return float(waypoint_z_m), False
        return self.raise_height(waypoint_z_m, aircraft_z_m), True

    def raise_height(self, waypoint_z_m: float, aircraft_z_m: float) -> float:
        """The waypoint height after one raising frame (counted in `raises`)."""
        cfg = self.cfg
        base = waypoint_z_m if cfg.raise_mode == "increment" else max(waypoint_z_m, aircraft_z_m)
        new = base + cfg.raise_step_m
        if cfg.raise_min_lead_m is not None:  # each raising frame is worth a climb of at least this
            new = max(new, aircraft_z_m + cfg.raise_min_lead_m)
        if cfg.raise_lead_max_m is not None:  # capped above the aircraft, but never lowered
            new = max(float(waypoint_z_m), min(new, aircraft_z_m + cfg.raise_lead_max_m))
        self.raises += 1
        return float(new)

    def theta_max_rad(self, alpha_rad: float) -> float:
        if self.theta_max is None:
            raise ValueError("FixedWingPolicy needs theta_max (a value or theta_max_rad(alpha)) for theta_r")
        return float(self.theta_max(alpha_rad)) if callable(self.theta_max) else float(self.theta_max)

    def theta_r_exceeded(self, theta_r_rad: float | None, alpha_rad: float) -> bool:
        """True when the obstacle top's relative pitch theta_r exceeds theta_max(alpha); logged at onset.
        Pass the filtered alpha (`filter_alpha`): theta_max is steep in alpha."""
        exceeded = theta_r_rad is not None and theta_r_rad > self.theta_max_rad(alpha_rad)
        if exceeded and not self._flagging:
            self.theta_r_flags += 1
            log.info(
                "theta_r %.1f deg > theta_max %.1f deg: obstacle too steep to climb over",
                np.degrees(theta_r_rad),
                np.degrees(self.theta_max_rad(alpha_rad)),
            )
        self._flagging = exceeded
        return bool(exceeded)
