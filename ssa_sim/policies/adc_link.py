"""The fixed wing's one-way link from the camera to the autopilot (paper sections 4.3.1 and 5.1).

Camera side (`AdcLink`): the camera has no state, so it bins with the level horizon (0, 0); it sends
(max S_b, S_all) as two voltages 0..Vref (3.3 V), each scaled by a full scale chosen so that the signal
can never leave the range: by default the number of pixels above the level horizon in the largest bin
(max S_b; 16 x 60 = 960 px for 160x120, B = 10, no tilt) and in all bins (S_all; 9600 px, the top half).
The autopilot samples them with a 10-bit ADC as integers 0..1024 (counts = round(1024 V / Vref)); a
user-set smaller full scale saturates at 1024.

Optionally (`attitude_compensation`) the autopilot subtracts from the max-S_b channel, in counts, the
ground that this camera sees at the autopilot's attitude estimate over flat, open land
(`LevelHorizonGround`): in turbulence that ground, not an obstacle, is what crosses the threshold.
"""

from __future__ import annotations

import copy
import math
from typing import Any

from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.detector import Detection, Detector


class AdcLink:
    """Scales pixel sums to volts and quantises them to ADC counts.

    cfg: the FixedWingConfig (ssa.fixed_wing). full_scale_sb_px, full_scale_all_px: the pixel values that map to Vref.
    """

    def __init__(self, cfg: Any, full_scale_sb_px: float, full_scale_all_px: float):
        if not (full_scale_sb_px > 0 and full_scale_all_px > 0):
            raise ValueError("ADC full scales must be positive")
        self.cfg = cfg
        self.full_scale_sb_px = float(full_scale_sb_px)
        self.full_scale_all_px = float(full_scale_all_px)

    @classmethod
    def for_binner(cls, cfg: Any, binner: HorizonBinner) -> AdcLink:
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

    def __init__(self, binner: HorizonBinner, cfg: Any):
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
