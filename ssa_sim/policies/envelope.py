"""`ssa.policy: envelope` — the fixed wing climbs what it can climb, turns away from what it cannot, and
slows down while an obstacle is ahead (paper sections 4.3.2 and 6, issue 13).

It is raise_waypoint (policies/raise_waypoint.py: the link, waypoint raising, the theta_r crash explanation)
plus, per camera frame:
- theta_lim = min(theta_max(alpha), asin(climb_max / V)): the vehicle's pitch limit and the steepest
  flight path the autopilot will fly, its climb-rate clip at the estimated airspeed V (at 12 m/s the
  clip, 12 deg, binds long before theta_max);
- slow: while a detection (a raising frame) is less than slow_hold_s old, the commanded airspeed is the
  minimum safe one (v_min x slow_margin): the climb angle asin(climb_max / V) grows as V falls;
- turn away: after confirm_frames raising frames in a row with theta_r >= theta_lim - margin, the heading
  turns by turn_deg towards the side of the image with fewer obstacle pixels (the autopilot clips the bank
  at its limit: a rudder-only airframe turns no faster), for at least turn_min_s and until nothing has been
  detected for clear_s; the waypoint keeps rising meanwhile, so the next approach comes in higher. Then it
  flies to the mission's waypoint again.
The decision uses the estimated state: V = |estimated velocity|, alpha = pitch - flight-path angle (what
the autopilot's stall protection uses), low-passed with ssa.fixed_wing.alpha_filter_tau_s.

Link: one_way (default) as raise_waypoint; theta_r and the left/right balance travel as two more 10-bit
channels (AdcLink.encode_angle / encode_ratio). two_way: the camera projects the true horizon from the
autopilot's attitude, so the attitude window and settle time are dropped (a banked or nose-down frame is
as good as a level one).
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.frames import forward_enu, wrap_pi
from ssa_sim.policies.base import FrameInput, FrameOutcome, PolicyContext
from ssa_sim.policies.raise_waypoint import FixedWingPolicy, RaiseWaypointPolicy
from ssa_sim.state import NavCommand

NAN = math.nan


class EnvelopeConfig(StrictModel):
    """The fixed wing's envelope policy (`ssa.policy: envelope`, this module; issue 13)."""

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


class EnvelopePolicy(RaiseWaypointPolicy):
    name = "envelope"
    event_kinds = (*RaiseWaypointPolicy.event_kinds, "turn_away", "turn_away_end")

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        self.ecfg = ctx.cfg.ssa.envelope
        self.two_way = self.fw_cfg.link == "two_way"
        if self.two_way:  # the camera knows the attitude: listen to it at any attitude, at once
            open_cfg = self.fw_cfg.model_copy(
                update={"attitude_window_deg": 90.0, "pitch_up_window_deg": 90.0, "attitude_settle_s": 0.0}
            )
            self.rule = FixedWingPolicy(open_cfg, ctx.vehicle.theta_max_rad)
        v = ctx.vehicle
        e = self.ecfg
        self.v_slow = (
            e.slow_airspeed_mps if e.slow_airspeed_mps is not None else v.min_speed_mps * e.slow_margin
        )
        self.climb_max_mps = float(v.climb_rate_max_mps)
        self._alpha_f: float | None = None
        self._time_s = 0.0
        self._last_detect_s = -math.inf
        self._over = 0
        self._turn_heading = NAN
        self._turn_start_s = -math.inf
        self.turn_aways = 0
        self._slow_frames = 0
        self.theta_lim_rad = NAN

    @classmethod
    def fits(cls, vehicle, ssa_cfg) -> str | None:  # noqa: ARG003
        if vehicle.min_speed_mps <= 0.0:
            return "it turns within a bank limit and slows to a minimum airspeed: a fixed wing only"
        return None

    @property
    def turning(self) -> bool:
        return math.isfinite(self._turn_heading)

    def _alpha_est(self, est, dt: float) -> float:
        """The autopilot's angle-of-attack estimate (pitch - flight-path angle), low-passed."""
        v = np.asarray(est.velocity_enu_mps, dtype=float)
        speed = max(float(np.linalg.norm(v)), 1.0)
        a = float(est.pitch_rad) - math.asin(max(-1.0, min(1.0, float(v[2]) / speed)))
        tau = self.fw_cfg.alpha_filter_tau_s
        if self._alpha_f is None or tau == 0.0:
            self._alpha_f = a
        else:
            self._alpha_f += (1.0 - math.exp(-dt / tau)) * (a - self._alpha_f)
        return self._alpha_f

    def theta_limit_rad(self, alpha_rad: float, airspeed_mps: float) -> float:
        """The steepest obstacle top the aircraft can climb over: min(theta_max(alpha), asin(climb / V))."""
        gam = math.asin(min(1.0, self.climb_max_mps / max(airspeed_mps, 1e-6)))
        return min(self.rule.theta_max_rad(alpha_rad), gam)

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        out = super().on_frame(frame)  # the link, theta_r flag, crash history and waypoint raising
        t, est, e = frame.time_s, frame.est, self.ecfg
        self._time_s = t
        alpha = self._alpha_est(est, self.ctx.camera_dt_s)
        if not frame.armed:
            return out
        speed = float(np.linalg.norm(np.asarray(est.velocity_enu_mps, dtype=float)))
        self.theta_lim_rad = self.theta_limit_rad(alpha, speed)
        detected = out.climbing  # a raising frame: triggered, inside the attitude window
        if detected:
            self._last_detect_s = t
        th = out.theta_r_rad
        if math.isfinite(th) and not self.two_way:  # over the one-way link: a 10-bit channel of its own
            th = self.link.decode_angle(self.link.encode_angle(th))
        over = detected and math.isfinite(th) and th >= self.theta_lim_rad - e.margin_rad
        self._over = self._over + 1 if over else 0
        if self.turning and t - self._turn_start_s >= e.turn_min_s and t - self._last_detect_s >= e.clear_s:
            self._turn_heading = NAN
            self.ctx.emit(t, "turn_away_end", frame.state.position_enu_m, "")
        if not self.turning and self._over >= e.confirm_frames:
            bins = np.asarray(frame.detection.bins, dtype=float)
            half = bins.size // 2
            left, right = float(bins[:half].sum()), float(bins[bins.size - half :].sum())
            balance = (right - left) / max(left + right, 1e-9)  # > 0: more on the right
            if not self.two_way:
                balance = self.link.decode_ratio(self.link.encode_ratio(balance, -1.0, 1.0), -1.0, 1.0)
            side = -1.0 if balance > 0.0 else 1.0  # towards the emptier side
            self._turn_heading = float(wrap_pi(float(est.yaw_rad) + side * e.turn_rad))
            self._turn_start_s = t
            self.turn_aways += 1
            self.ctx.emit(t, "turn_away", frame.state.position_enu_m,
                          f"theta_r {math.degrees(th):.1f} deg >= theta_lim {math.degrees(self.theta_lim_rad):.1f} deg, "
                          f"{'right' if side > 0 else 'left'}")  # fmt: skip
        if self.slow:
            self._slow_frames += 1
        return out

    @property
    def slow(self) -> bool:
        return self.turning or self._time_s - self._last_detect_s < self.ecfg.slow_hold_s

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        tgt = np.asarray(target_enu_m, dtype=float).copy()
        speed = min(cruise_speed_mps, self.v_slow) if self.slow else cruise_speed_mps
        if self.turning:
            p = np.asarray(est.position_enu_m, dtype=float)
            tgt[:2] = p[:2] + self.ecfg.lookahead_m * forward_enu(self._turn_heading)[:2]
        return NavCommand(tgt, float(speed), None)

    def on_respawn(self, height_m: float) -> None:
        self._turn_heading = NAN
        self._over = 0

    def summary(self) -> dict:
        return {
            **super().summary(),
            "turn_aways": self.turn_aways,
            "slow_time_s": round(self._slow_frames * self.ctx.camera_dt_s, 6),
        }
