"""`ssa.policy: ascend` — the rotorcraft's ascend-only SSA (paper section 4.1 and the no-state variant
of 4.2.1): RotorcraftPolicy is the rule, AscendPolicy puts it behind the loop's policy interface.

Rule: ascend while the filtered S_all > tau_all or any centre bin S_b > tau_b; while ascending, slow to
0.2 m/s (not to 0: the GPS track is needed for heading control). With the defaults the climb lasts exactly
as long as the detection is above the thresholds and the low-pass filter's lag gives the margin for the
body (the paper's rule); two options add margin: cfg.climb_stop_fraction < 1 keeps a climb going until the
detection falls below that fraction of the thresholds (hysteresis), and cfg.clearance_m is added to the
held height after the climb (see nav_command).

No-state condition (cfg.use_state = False): the horizon was projected at (0, 0), so a detection is only
trusted, and a climb only commanded, while the autopilot's |pitch| and |roll| estimates are within
cfg.no_state_gate_deg; otherwise the autopilot keeps flying its mission.

Uncertainty: a detection whose expected fraction of misclassified obstacle pixels exceeds
cfg.uncertainty_limit does not trigger a climb (e.g. clouds mistaken for obstacles, which would make the
vehicle climb to its ceiling); the refusal is flagged in the Decision and logged when it starts. With
cfg.uncertainty_starts_only it only refuses to START a climb: a climb begun on a confident detection is not
ended because the view became uncertain (thin obstacles such as the chimneys have leaf uncertainties near
0.4 close up, and ending the climb there flew the helicopter into them).
"""

from __future__ import annotations

import copy
import logging
import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.perception.detector import Detection
from ssa_sim.policies.base import AvoidancePolicy, FrameInput, FrameOutcome, PolicyContext
from ssa_sim.state import NavCommand

log = logging.getLogger(__name__)
NAN = math.nan

# Decision.reason values
CLEAR = "clear"  # below both thresholds
S_ALL = "s_all"  # S_all > tau_all
CENTRE_BIN = "centre_bin"  # a centre bin S_b > tau_b (and S_all below tau_all)
ATTITUDE_GATE = "attitude_gate"  # above threshold, but no-state and |pitch| or |roll| too large
UNCERTAIN = "uncertain"  # above threshold, but too uncertain
AGENT = "agent"  # an outside agent's decision overrode the rule (ssa_sim.envs)


@dataclass(frozen=True)
class Decision:
    """ascend: command a climb (at the slow speed). reason: one of the constants above.
    refused_uncertain: a detection was dropped for its uncertainty. gated: dropped by the no-state
    attitude gate. uncertain_fraction, uncertainty_sum: copied from the detection, for the log."""

    ascend: bool
    reason: str
    refused_uncertain: bool = False
    gated: bool = False
    uncertain_fraction: float = 0.0
    uncertainty_sum: float = 0.0


class RotorcraftPolicy:
    """Maps detections to climb / slow-down decisions, and decisions to NavCommands.

    It also keeps the height reached by the last climb plus a clearance margin (`hold_height_m`), so that the
    vehicle does not sink back onto the obstacle when the climb ends: `nav_command` holds max(waypoint z,
    hold height), and flies slowly until the margin is climbed. A mission
    that forces a height (the stars of Fig. 9) calls `release_hold()` when that waypoint becomes active.
    """

    def __init__(self, cfg):  # the `ssa:` block (SsaConfig)
        self.cfg = cfg
        self.reset()

    def reset(self) -> None:
        self.hold_height_m: float | None = None
        self._last_reason = CLEAR

    def release_hold(self) -> None:
        self.hold_height_m = None

    def decide(self, detection: Detection, est_roll_rad: float, est_pitch_rad: float) -> Decision:
        cfg = self.cfg
        info = dict(
            uncertain_fraction=detection.uncertain_fraction, uncertainty_sum=detection.uncertainty_sum
        )
        above = detection.above_threshold
        f = cfg.climb_stop_fraction
        climbing = self._last_reason in (S_ALL, CENTRE_BIN)
        if not above and f < 1.0 and climbing:  # hysteresis while climbing
            above = detection.s_b_max > f * cfg.tau_b_px  # the centre rule only: S_all is "much in view"
        if not above:
            decision = Decision(False, CLEAR, **info)
        elif not cfg.use_state and (
            abs(est_roll_rad) > cfg.no_state_gate_rad or abs(est_pitch_rad) > cfg.no_state_gate_rad
        ):
            decision = Decision(False, ATTITUDE_GATE, gated=True, **info)
        elif (
            cfg.uncertainty_limit is not None
            and detection.uncertain_fraction > cfg.uncertainty_limit
            and not (climbing and cfg.uncertainty_starts_only)
        ):
            decision = Decision(False, UNCERTAIN, refused_uncertain=True, **info)
        else:
            reason = S_ALL if detection.above_all else CENTRE_BIN
            decision = Decision(True, reason, **info)
        if decision.reason != self._last_reason:
            if decision.refused_uncertain:
                log.info(
                    "climb refused: uncertain detection (fraction %.2f > %.2f, S_all %.0f px)",
                    detection.uncertain_fraction,
                    cfg.uncertainty_limit,
                    detection.s_all,
                )
            else:
                log.debug("SSA decision %s -> %s", self._last_reason, decision.reason)
            self._last_reason = decision.reason
        return decision

    def nav_command(
        self,
        decision: Decision,
        waypoint_enu_m: np.ndarray,
        est_height_m: float,
        cruise_speed_mps: float,
    ) -> NavCommand:
        """The autopilot command: fly to the waypoint at cruise speed, holding max(waypoint z, hold height);
        when ascending, at the slow speed with the configured climb rate.

        The hold height is the highest estimated height reached while ascending plus cfg.clearance_m; after
        the climb the vehicle stays slow (and keeps the climb rate) until it is within
        cfg.clearance_tolerance_m of it, so it does not cruise into the obstacle it just climbed to."""
        cfg = self.cfg
        wp = np.asarray(waypoint_enu_m, dtype=float)
        if decision.ascend:
            self.hold_height_m = max(est_height_m + cfg.clearance_m, self.hold_height_m or -np.inf)
            target = np.array([wp[0], wp[1], max(wp[2], self.hold_height_m)])
            return NavCommand(target, cfg.slow_speed_mps, cfg.climb_rate_mps)
        if self.hold_height_m is None:
            return NavCommand(wp.copy(), cruise_speed_mps, None)
        z = max(wp[2], self.hold_height_m)
        if cfg.clearance_m > 0.0 and est_height_m < self.hold_height_m - cfg.clearance_tolerance_m:
            return NavCommand(np.array([wp[0], wp[1], z]), cfg.slow_speed_mps, cfg.climb_rate_mps)
        return NavCommand(np.array([wp[0], wp[1], z]), cruise_speed_mps, None)


class RuleHooks:
    """The loop hooks shared by the policies that drive a RotorcraftPolicy as `self.rule`."""

    rule: RotorcraftPolicy

    def height_ref_m(self, cmd: NavCommand | None) -> float:
        return math.nan if cmd is None else float(cmd.target_enu_m[2])

    def on_waypoint(self, index: int, forced_height: bool) -> None:
        if forced_height:
            self.rule.release_hold()  # a star forces the height back down

    def on_respawn(self, height_m: float) -> None:
        # keep the new height, or it would fly straight back down into the obstacle
        self.rule.hold_height_m = max(self.rule.hold_height_m or -math.inf, height_m)


_NOT_ARMED = Decision(False, CLEAR)


class AscendPolicy(RuleHooks, AvoidancePolicy):
    name = "ascend"

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        self.rule = RotorcraftPolicy(ctx.cfg.ssa)
        self._decision = _NOT_ARMED

    @property
    def climbing(self) -> bool:
        return self._decision.ascend

    @classmethod
    def fits(cls, vehicle, ssa_cfg) -> str | None:
        if vehicle.min_speed_mps > ssa_cfg.slow_speed_mps:
            return (f"it cannot fly at ssa.slow_speed_mps {ssa_cfg.slow_speed_mps:g} m/s "
                    f"(its minimum is {vehicle.min_speed_mps:g} m/s)")  # fmt: skip
        return None

    @property
    def command_each_tick(self) -> bool:  # the climb follows the estimated height every tick
        return self.climbing

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        det = frame.detection
        theta_r = det.theta_r_centre_rad if det.theta_r_centre_rad is not None else NAN
        if not frame.armed:
            self._decision = _NOT_ARMED
            return FrameOutcome(theta_r_rad=theta_r)
        d = self.rule.decide(det, frame.est.roll_rad, frame.est.pitch_rad)
        if frame.action is not None and bool(frame.action) != d.ascend:  # an agent overrides the rule
            d = Decision(bool(frame.action), AGENT)
        self._decision = d
        return FrameOutcome(d.ascend, d.refused_uncertain, d.gated, theta_r)

    def preview(self, frame: FrameInput) -> bool:
        """Whether the rule would climb on this frame, leaving the policy as it is."""
        return (
            frame.armed
            and copy.deepcopy(self.rule)
            .decide(frame.detection, frame.est.roll_rad, frame.est.pitch_rad)
            .ascend
        )

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        return self.rule.nav_command(
            self._decision, target_enu_m, float(est.position_enu_m[2]), cruise_speed_mps
        )
