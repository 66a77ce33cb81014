"""`ssa.policy: raise_waypoint` — the fixed wing's SSA of paper 4.3.1 / 5.1 behind the loop's interface.

Camera side: the no-state detection goes over the one-way 10-bit AdcLink; autopilot side: FixedWingPolicy
raises the mission's height reference (ssa/fixed_wing.py). Each frame also flags theta_r > theta_max(alpha):
theta_r is the highest obstacle pixel of the centre bins above the world horizontal (level-horizon
elevation + estimated pitch + any mount tilt the SSA side does not know), alpha low-passed.

Crash explanation (docs/results.md): a crash is "explained by theta_r > theta_max" (`crash_explained`
event, summary `crashes_explained_by_theta_r`) when the flag was raised at a camera frame of the last
ssa.fixed_wing.explain_window_s, after the previous respawn and at least explain_min_lead_s before the
impact. The detail adds the geometric check at the first trigger of that window with the obstacle's top
above the aircraft (`crash_explained_geometric` when the true theta_r already exceeded theta_max).
"""

from __future__ import annotations

import collections
import copy
import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.ssa.avoidance import AvoidancePolicy, FrameInput, FrameOutcome, PolicyContext
from ssa_sim.ssa.fixed_wing import AdcLink, FixedWingPolicy, LevelHorizonGround

NAN = math.nan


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

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        cfg = ctx.cfg
        self.fw_cfg = cfg.ssa.fixed_wing
        self.link = AdcLink.for_binner(self.fw_cfg, ctx.perception.binner)
        self.rule = FixedWingPolicy(cfg.ssa, ctx.vehicle.theta_max_rad)
        self.signal_threshold = self.fw_cfg.threshold_counts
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
            return FrameOutcome(adc=adc, theta_r_rad=theta_r)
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
        return FrameOutcome(climbing=raised, gated=not raised and triggered, adc=adc, theta_r_rad=theta_r)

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
