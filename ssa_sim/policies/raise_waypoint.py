"""`ssa.policy: raise_waypoint` — the fixed wing's SSA of paper sections 4.3.1 and 5.1.

Camera side: the no-state detection goes over the one-way 10-bit AdcLink (policies/adc_link.py).
Autopilot side (`FixedWingPolicy`): no slow-down. When the max-S_b channel exceeds the threshold and the
autopilot's roll estimate is within +-attitude_window_deg and its pitch estimate within
[-attitude_window_deg, +pitch_up_window_deg] (the paper's [-5, 5] deg when pitch_up_window_deg = 5 or
None; by default the nose-up side is open to 20 deg, see FixedWingConfig), the next waypoint is raised
by 0.5 m per camera frame (raise_mode "increment"), or first set to the aircraft's height and raised from
there ("to_aircraft_height", the paper's suggestion in 5.2), optionally at least raise_min_lead_m and
at most raise_lead_max_m above the aircraft.

Each frame also flags theta_r > theta_max(alpha): obstacles whose top is steeper than the aircraft can
climb. theta_r is the highest obstacle pixel of the centre bins above the world horizontal (level-horizon
elevation + estimated pitch + any mount tilt the SSA side does not know), alpha low-passed.

Crash explanation (docs/results.md): a crash is "explained by theta_r > theta_max" (`crash_explained`
event, summary `crashes_explained_by_theta_r`) when the flag was raised at a camera frame of the last
ssa.fixed_wing.explain_window_s, after the previous respawn and at least explain_min_lead_s before the
impact. The detail adds the geometric check at the first trigger of that window with the obstacle's top
above the aircraft (`crash_explained_geometric` when the true theta_r already exceeded theta_max).

Its settings are the `ssa.fixed_wing:` block (FixedWingConfig; ADC values in counts of the 10-bit link).
"""

from __future__ import annotations

import collections
import copy
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from ssa_sim.config import StrictModel
from ssa_sim.policies.adc_link import AdcLink, LevelHorizonGround
from ssa_sim.policies.base import (
    SSA_EVENTS,
    AvoidancePolicy,
    FrameInput,
    FrameOutcome,
    PolicyContext,
    SignalPlot,
)

log = logging.getLogger(__name__)
NAN = math.nan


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
    # the last explain_window_s before it (and after the previous respawn): see ssa_sim/policies/raise_waypoint.py...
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


class FixedWingPolicy:
    """Raises the next waypoint on detections (autopilot side).

    cfg: the `ssa:` block (SsaConfig; its fixed_wing part is used) or a FixedWingConfig.
    theta_max: the aircraft's maximal pitch angle, a value in radians or a callable theta_max_rad(alpha);
        only needed for `theta_r_exceeded`.
    """

    def __init__(self, cfg, theta_max: float | Callable[[float], float] | None = None):
        self.cfg: FixedWingConfig = cfg if isinstance(cfg, FixedWingConfig) else cfg.fixed_wing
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


@dataclass
class LinkOutcome(FrameOutcome):
    """A frame's outcome with the two channels the autopilot received (max S_b, S_all), in counts."""

    adc: tuple[int, int] | None = None


@dataclass(frozen=True)
class _FrameRecord:
    time_s: float
    position_enu_m: np.ndarray
    triggered: bool
    flagged: bool
    theta_max_rad: float
    airspeed_mps: float


class RaiseWaypointPolicy(AvoidancePolicy):
    name = "raise_waypoint"
    event_kinds = (*SSA_EVENTS, "crash_explained", "crash_explained_geometric", "theta_r_exceeds_max")

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        cfg = ctx.cfg
        self.fw_cfg = cfg.ssa.fixed_wing
        self.link = AdcLink.for_binner(self.fw_cfg, ctx.perception.binner)
        self.rule = FixedWingPolicy(cfg.ssa, ctx.vehicle.theta_max_rad)
        self.signal_plot = SignalPlot("adc_s_b", self.fw_cfg.threshold_counts, "camera signal (max $S_b$)",
                                      "ADC value (0..1024)")  # fmt: skip
        # the part of the mount tilt the SSA side does not know: theta_r must be relative to the real mount
        self._tilt_unknown_rad = cfg.camera.model().tilt_rad - cfg.camera.ssa_model().tilt_rad
        self._use_state = cfg.ssa.use_state
        # with state the camera projects the estimated horizon itself: nothing to compensate
        self._ground = (
            LevelHorizonGround(ctx.perception.binner, cfg.ssa)
            if self.fw_cfg.attitude_compensation and not self._use_state
            else None
        )
        n_hist = int(math.ceil(self.fw_cfg.explain_window_s / ctx.camera_dt_s)) + 1
        self._hist: collections.deque[_FrameRecord] = collections.deque(maxlen=n_hist)
        self._flag = False
        self._explained = 0
        self._explained_geometric = 0

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        det, est, state, rule = frame.detection, frame.est, frame.state, self.rule
        dt = self.ctx.camera_dt_s
        adc = self._signal(det, est, self._ground)
        alpha_f = rule.filter_alpha(state.alpha_rad, dt)  # theta_max(alpha) is steep in alpha
        theta_max = rule.theta_max_rad(alpha_f)
        theta_r, flag = NAN, False
        if det.theta_r_centre_rad is not None:
            # the obstacle top's elevation above the world horizontal as the autopilot knows it
            theta_r = (
                det.theta_r_centre_rad + self._tilt_unknown_rad + (0.0 if self._use_state else est.pitch_rad)
            )
            flag = rule.theta_r_exceeded(theta_r, alpha_f)
        if flag and not self._flag:
            self.ctx.emit(frame.time_s, "theta_r_exceeds_max", state.position_enu_m,
                          f"theta_r {math.degrees(theta_r):.1f} deg > theta_max {math.degrees(theta_max):.1f} deg")  # fmt: skip
        self._flag = flag
        triggered = rule.triggered(*adc)
        self._hist.append(
            _FrameRecord(
                frame.time_s, state.position_enu_m.copy(), triggered, flag, theta_max, state.airspeed_mps
            )
        )
        if not frame.armed:
            return LinkOutcome(theta_r_rad=theta_r, adc=adc)
        mission = self.ctx.mission
        new_z, raised = rule.update(
            adc[0], adc[1], est.roll_rad, est.pitch_rad, mission.height_ref_m, float(est.position_enu_m[2]), dt,
        )  # fmt: skip
        if frame.action is not None and bool(frame.action) != raised:  # an agent overrides the rule
            raised = bool(frame.action)
            z_ref = mission.height_ref_m
            new_z = rule.raise_height(z_ref, float(est.position_enu_m[2])) if raised else z_ref
        if raised:
            mission.set_height_ref(new_z)
        return LinkOutcome(climbing=raised, gated=not raised and triggered, theta_r_rad=theta_r, adc=adc)

    def telemetry(self, outcome: FrameOutcome, detection) -> tuple:
        adc = getattr(outcome, "adc", None)  # None before the first frame
        head = super().telemetry(outcome, detection)[:4]
        return (*head, NAN, NAN) if adc is None else (*head, adc[0], adc[1])

    def video_labels(self, outcome: FrameOutcome) -> tuple[str, str]:
        adc = getattr(outcome, "adc", None)
        return ("" if adc is None else f"  adc {adc[0]}"), super().video_labels(outcome)[1]

    def _signal(self, det, est, ground: LevelHorizonGround | None) -> tuple[int, int]:
        """The two channels as the rule reads them: received, less the expected ground (if compensating)."""
        adc = self.link.encode(det)
        if ground is None:
            return adc
        return ground.compensate(self.link, adc, est.roll_rad, est.pitch_rad, self.ctx.camera_dt_s)

    def preview(self, frame: FrameInput) -> bool:
        """Whether the rule would raise the waypoint on this frame, leaving the policy as it is."""
        if not frame.armed:
            return False
        est = frame.est
        adc = self._signal(frame.detection, est, copy.deepcopy(self._ground))
        return copy.deepcopy(self.rule).update(adc[0], adc[1], est.roll_rad, est.pitch_rad, self.ctx.mission.height_ref_m,
                                               float(est.position_enu_m[2]), self.ctx.camera_dt_s)[1]  # fmt: skip

    def crash_detail(self, time_s: float, obstacle: str) -> str:
        hist = list(self._hist)
        self._hist.clear()  # a flag raised before this crash explains nothing after the respawn
        fw, t = self.fw_cfg, time_s
        flagged = [h for h in hist if h.flagged and h.time_s <= t - fw.explain_min_lead_s + 1e-9]
        text = f" (theta_r>theta_max {'yes' if flagged else 'no'}"
        if flagged:  # the earliest flagged frame of the window
            lead = t - flagged[0].time_s
            text += f", flagged from {lead:.1f} s before"
            self._explained += 1
            self.ctx.emit(
                t,
                "crash_explained",
                flagged[0].position_enu_m,
                f"{obstacle} flagged from {lead:.1f} s before",
            )
        if obstacle == "ground":
            return text + ")"
        ob = self.ctx.world.obstacle(obstacle)

        def true_theta_r(h: _FrameRecord) -> float:  # elevation of the obstacle's top seen from there
            x, y, z = (float(v) for v in h.position_enu_m)
            return math.atan2(ob.top_m - z, max(ob.primitive.footprint_distance(x, y), 1e-6))

        # first detection of THIS obstacle: a trigger while its top stood above the aircraft
        first = next((h for h in hist if h.triggered and true_theta_r(h) > 0.0), None)
        if first is None:
            above = any(true_theta_r(h) > 0.0 for h in hist)
            text += f"; no trigger with its top above the aircraft in the last {fw.explain_window_s:g} s" + (
                "" if above or not hist else " (it was below the aircraft: flown down onto it)"
            )
        elif math.isfinite(first.theta_max_rad):
            geo = true_theta_r(first)
            text += (f"; first trigger {t - first.time_s:.1f} s before: true theta_r {math.degrees(geo):.1f} deg vs "
                     f"theta_max {math.degrees(first.theta_max_rad):.1f} deg")  # fmt: skip
            if first.airspeed_mps > 0.0:  # the steepest flight path the autopilot flies (its climb clip)
                gam = math.asin(min(1.0, self.ctx.vehicle.climb_rate_max_mps / first.airspeed_mps))
                text += f", autopilot climb angle {math.degrees(gam):.1f} deg"
            if geo > first.theta_max_rad:
                self._explained_geometric += 1
                self.ctx.emit(t, "crash_explained_geometric", first.position_enu_m, obstacle)
        return text + ")"

    def summary(self) -> dict:
        return {
            "crashes_explained_by_theta_r": self._explained,
            "crashes_explained_geometric": self._explained_geometric,
        }
