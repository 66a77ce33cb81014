"""Configuration of the SSA perception and the ascend-only policies (paper sections 4.1, 4.3.1, 5.1).

Angles are given in degrees here because these models are what a user writes in an experiment YAML;
the `*_rad` properties convert them once, and the code uses radians only. Pixel counts are in pixels
of the camera image (160x120 by default), ADC values in counts of the 10-bit link (0..1024).

The thresholds have no values in the paper; the defaults are starting points to be tuned in the loop.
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


class FixedWingConfig(StrictModel):
    """The fixed wing of sections 4.3.1 and 5.1: camera -> autopilot over two ADC channels, one way."""

    # Autopilot side: raise the next waypoint when the max-S_b channel exceeds this many counts.
    threshold_counts: int = Field(32, ge=0, le=1024)
    # Optional second rule on the S_all channel (the paper's experiment uses only max S_b): None = off.
    threshold_all_counts: int | None = Field(None, ge=0, le=1024)
    attitude_window_deg: float = Field(5.0, gt=0.0, le=90.0)  # |roll|, -pitch <= this to act
    # Nose-up side of the pitch window: act while -attitude_window_deg <= pitch <= pitch_up_window_deg.
    # The no-state camera assumes a level horizon; nose DOWN puts ground above that line (false
    # obstacles), nose UP only moves the true horizon down the image, hiding obstacle pixels, so a
    # detection seen nose-up is real. 20 deg is the EasyStar autopilot's pitch limit: the window stays
    # open over the whole climb (it climbs at 5-10 deg; the paper's symmetric +-5 deg refused raising
    # exactly while climbing). None = attitude_window_deg, the paper's symmetric [-5, 5] deg (section 5.1).
    pitch_up_window_deg: float | None = Field(20.0, gt=0.0, le=90.0)
    # After the attitude leaves the window (a bank, a nose-down), raise only once it has been back inside
    # for this long: the camera's bin sums are low-passed (filter_tau_s), so the first frames after a
    # turn's roll-out still count the ground seen banked. 0 = off (the paper).
    attitude_settle_s: float = Field(0.0, ge=0.0)
    raise_step_m: float = Field(0.5, gt=0.0)  # per camera frame
    # increment: waypoint += step (the paper's experiment); to_aircraft_height: the waypoint first jumps
    # to the aircraft's (estimated) height, then keeps rising by the step (the paper's suggestion, 5.2).
    raise_mode: Literal["increment", "to_aircraft_height"] = "increment"
    # Never raise the waypoint more than this above the aircraft's (estimated) height; None = no cap (the
    # paper). 0.5 m per frame at 30 Hz is 15 m/s of waypoint, the EasyStar climbs at <= 2.5 m/s: once the
    # pitch window no longer pauses the raising during the climb, an uncapped waypoint runs ~100 m above
    # the aircraft on one obstacle and it climbs on long after passing it.
    raise_lead_max_m: float | None = Field(None, gt=0.0)
    # A raising frame puts the waypoint at least this far above the aircraft's (estimated) height; None =
    # off (the paper). Why: the level-horizon camera is blind below its own pitch, so a climb (nose up
    # 8-14 deg) hides the obstacle that triggered it after 2-8 frames (1-4 m of waypoint); each detection
    # burst must be worth a real climb, or the aircraft steps up 2-4 m per burst and clips the top.
    raise_min_lead_m: float | None = Field(None, gt=0.0)
    # Camera side of the link.
    adc_vref_v: float = Field(3.3, gt=0.0)
    adc_max_counts: int = Field(1024, ge=1)
    # Which bins the camera takes the maximum S_b over: all bins (the text of section 5.1) or the centre
    # bins (the rotorcraft rule).
    sb_source: Literal["all", "centre"] = "all"
    # Autopilot side of the one-way link: subtract from the max-S_b channel the ground that the
    # level-horizon camera sees at the autopilot's own attitude estimate over flat, open ground
    # (low-passed like the camera's bin sums). Turbulence rolls and pitches the aircraft within the
    # window, putting ground above the level line; the autopilot knows its attitude, the camera does
    # not (docs/sensitivity.md, "Attitude compensation"). False = the paper.
    attitude_compensation: bool = False
    # Full scale (pixels mapped to adc_vref_v). None: the number of pixels above the level horizon in the
    # largest bin (max S_b) / in all bins (S_all), so that the signals always fall in range.
    full_scale_sb_px: float | None = Field(None, gt=0.0)
    full_scale_all_px: float | None = Field(None, gt=0.0)

    # one_way: the paper's link, camera -> autopilot only; the camera has no attitude and projects the
    # level horizon (condition no_state). two_way: the autopilot also sends its attitude estimate to the
    # camera, which then projects the true horizon (needs condition with_state); the envelope policy then
    # listens to the camera at any attitude (no window). Issue 13, paper section 6.
    link: Literal["one_way", "two_way"] = "one_way"
    # theta_max(alpha) is steep in alpha (EasyStar: -25 deg at alpha -1 deg, +19 deg at 2 deg), so the
    # instantaneous angle of attack (gusts, pitch oscillation) gives a jumpy limit: the theta_r flag uses
    # alpha low-passed with this time constant (s); 0 = unfiltered.
    alpha_filter_tau_s: float = Field(2.0, ge=0.0)
    # A crash counts as explained by theta_r > theta_max when the flag was raised at some camera frame in
    # the last explain_window_s before it (and after the previous respawn): see ssa_sim/ssa/raise_waypoint.py...
    explain_window_s: float = Field(10.0, gt=0.0)
    # ... but not in the last explain_min_lead_s: at the impact (6 m at 12 m/s) any wall ahead fills the
    # view and looks too steep; a flag raised only then explains nothing about the approach.
    explain_min_lead_s: float = Field(0.5, ge=0.0)

    @model_validator(mode="after")
    def _check_leads(self) -> FixedWingConfig:
        lo, hi = self.raise_min_lead_m, self.raise_lead_max_m
        if lo is not None and hi is not None and lo > hi:
            raise ValueError(f"raise_min_lead_m ({lo:g}) must not exceed raise_lead_max_m ({hi:g})")
        return self

    @property
    def attitude_window_rad(self) -> float:
        return math.radians(self.attitude_window_deg)

    @property
    def pitch_up_window_rad(self) -> float:
        up = self.attitude_window_deg if self.pitch_up_window_deg is None else self.pitch_up_window_deg
        return math.radians(up)


class DeviateConfig(StrictModel):
    """Rotorcraft deviation (`ssa.policy: deviate` / `ascend_or_deviate`, ssa/deviate.py; issue 13)."""

    # A bin is blocked when its filtered count exceeds this (None: bin_threshold_factor x tau_b_px). Far
    # away, the campus's skyline puts 15-30 px in every bin at 10-80 m of height (ascend-only climbs on it
    # to ~80 m at A); only a near obstacle fills a bin beyond ~3 x tau_b (a 3.5 m chimney 30 m above the
    # camera gives ~70 px at 100 m).
    bin_threshold_px: float | None = Field(None, gt=0.0)
    bin_threshold_factor: float = Field(3.0, gt=0.0)
    # A direction is free when its bin and this many bins on either side are free (room for the body).
    margin_bins: int = Field(1, ge=0)
    # ascend_or_deviate climbs instead of deviating when at least this fraction of the bins is blocked
    # ("obstacles in many directions") or no free direction is left in view; its climb rule (ssa/policy.py)
    # runs on the blocking threshold (centre bins) and on S_all > many_fraction x B x that threshold.
    many_fraction: float = Field(0.6, gt=0.0, le=1.0)
    # Horizontal speed while flying a deviation heading (slower: more frames per metre to react).
    deviate_speed_mps: float = Field(4.0, gt=0.0)
    # The steering target is this far ahead along the chosen heading (deviating) or along the leg.
    lookahead_m: float = Field(40.0, gt=0.0)
    # A chosen deviation heading is kept at least this long while its direction stays free (no chatter as
    # the view turns with the yaw).
    hold_s: float = Field(1.5, ge=0.0)
    # No free direction (pure deviate): hover and yaw this far towards the emptier side, then look again.
    search_turn_deg: float = Field(45.0, gt=0.0, le=180.0)
    # A deviation flies over ground the camera never saw from above, where a roof level with the camera
    # is invisible (below its horizon): on entering one, the height floor becomes the commanded reference
    # plus this, kept until a star forces the height down (docs/avoidance.md, "Height floor on deviations").
    rise_m: float = Field(3.0, ge=0.0)
    # Thin-structure cue: a periodic height dither of this amplitude (m) and period (s) in cruise, so that
    # a top level with the camera rises above its horizon for part of each period; 0 = off.
    dither_m: float = Field(0.0, ge=0.0)
    dither_period_s: float = Field(4.0, gt=0.0)
    # Crossing floor (docs/avoidance.md, "Crossing floor"): while the vehicle rises, a top ahead sinks
    # towards the horizon and its bin count shrinks linearly with the height gained (vertical parallax),
    # so a count that fell by dc over a rise dz bounds the top's height above the camera by dz c / dc.
    # A top found within crossing_band_m of the camera gets the height floor raised to clear it by
    # ssa.clearance_m, as a climb clears the obstacle it climbed. Counts are compared between frames of
    # the last crossing_window_s whose heading agrees within half a centre bin and which lie at least
    # crossing_rise_m lower; a fall smaller than crossing_min_drop_px (None: ssa.tau_b_px) is noise.
    # Off by default: measured on the 10-seed table it did not lower the crash count (docs/avoidance.md,
    # "Results after the crossing floor"); the floors it picks can sit in another top's band.
    crossing: bool = False
    crossing_rise_m: float = Field(1.0, gt=0.0)
    crossing_window_s: float = Field(3.0, gt=0.0, le=30.0)
    crossing_band_m: float = Field(4.0, gt=0.0)
    crossing_min_drop_px: float | None = Field(None, gt=0.0)

    @property
    def search_turn_rad(self) -> float:
        return math.radians(self.search_turn_deg)


class EnvelopeConfig(StrictModel):
    """The fixed wing's envelope policy (`ssa.policy: envelope`, ssa/envelope.py; issue 13)."""

    # Airspeed while an obstacle is ahead; None: the stall protection's v_min times slow_margin.
    slow_airspeed_mps: float | None = Field(None, gt=0.0)
    slow_margin: float = Field(1.15, ge=1.0)
    # Keep the slow airspeed this long after the last detection.
    slow_hold_s: float = Field(3.0, ge=0.0)
    # Turn away when theta_r >= theta_lim - margin (theta_lim: theta_max(alpha) and the autopilot's climb
    # angle asin(climb_max / V), whichever is lower).
    margin_deg: float = Field(2.0, ge=0.0)
    # A turn-away changes the heading by this much towards the emptier side of the image...
    turn_deg: float = Field(60.0, gt=0.0, le=180.0)
    # ...and holds it at least turn_min_s, and until nothing has triggered for clear_s.
    turn_min_s: float = Field(6.0, ge=0.0)
    clear_s: float = Field(3.0, ge=0.0)
    # The steering point of a turn-away lies this far ahead along the new heading.
    lookahead_m: float = Field(200.0, gt=0.0)
    # A turn-away only from this many consecutive triggered frames with theta_r over the limit (a single
    # frame of a gusty pitch is no reason to leave the path).
    confirm_frames: int = Field(3, ge=1)

    @property
    def margin_rad(self) -> float:
        return math.radians(self.margin_deg)

    @property
    def turn_rad(self) -> float:
        return math.radians(self.turn_deg)


class SsaConfig(StrictModel):
    """Perception (bins, filter, thresholds) and the avoidance policy's settings."""

    # An avoidance policy of ssa_sim.ssa.avoidance.POLICIES (ascend, raise_waypoint, ...); None = the
    # vehicle's default (its VehicleSpec.default_policy).
    policy: str | None = None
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
    no_state_gate_deg: float = Field(3.0, gt=0.0, le=90.0)
    # Refuse a climb when the expected fraction of misclassified obstacle pixels among the triggering
    # mass (summed leaf uncertainty / obstacle pixel count) exceeds this; None = never refuse. With the
    # segmenter's leaf uncertainty (minority-class proportion, <= 0.5) a limit >= 0.5 never refuses.
    uncertainty_limit: float | None = Field(0.4, gt=0.0, le=1.0)
    # True: the limit only refuses to START a climb; a climb begun on a confident detection goes on while
    # the detection stays above the thresholds, however uncertain (safety first). False: it also ends climbs.
    uncertainty_starts_only: bool = True
    climb_rate_mps: float = Field(1.0, gt=0.0)
    slow_speed_mps: float = Field(0.2, ge=0.0)  # rotorcraft horizontal speed while ascending
    # Rotorcraft: after a climb the held height is the height the climb reached PLUS this margin, and the
    # vehicle stays at the slow speed until it is within `clearance_tolerance_m` of it. The climb ends when
    # the obstacle top sinks below the horizon, i.e. at the camera's height; without a margin the body
    # (radius ~0.45 m) and the GPS height error (~1 m) leave it touching roofs and chimney tops.
    clearance_m: float = Field(0.0, ge=0.0)
    clearance_tolerance_m: float = Field(0.3, gt=0.0)
    # Rotorcraft hysteresis: once climbing, keep climbing while a centre S_b > f tau_b (f =
    # climb_stop_fraction; the S_all rule has none). 1 = the paper's rule (stop below the thresholds). A
    # far, narrow obstacle falls below tau_b while its top is still metres above the camera (a 3.5 m chimney
    # at 100 m: tau_b = 15 px is ~4 m above); f < 1 climbs on until the top is close to the horizon.
    climb_stop_fraction: float = Field(1.0, gt=0.0, le=1.0)
    fixed_wing: FixedWingConfig = FixedWingConfig()
    deviate: DeviateConfig = DeviateConfig()
    envelope: EnvelopeConfig = EnvelopeConfig()

    @model_validator(mode="after")
    def _check_centre_bins(self) -> SsaConfig:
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

    @model_validator(mode="after")
    def _check_link(self) -> SsaConfig:
        if self.fixed_wing.link == "two_way" and not self.use_state:
            raise ValueError(
                "fixed_wing.link two_way sends the attitude to the camera: set condition: with_state"
            )
        return self

    @property
    def centre_bins_resolved(self) -> tuple[int, ...]:
        return self.centre_bins if self.centre_bins is not None else default_centre_bins(self.n_bins)

    @property
    def no_state_gate_rad(self) -> float:
        return math.radians(self.no_state_gate_deg)
