"""`ssa.policy: ascend` — the rotorcraft's ascend-only rule (paper 4.1) behind the loop's policy interface.

The rule itself (thresholds, attitude gate, uncertainty, hold height) is RotorcraftPolicy (ssa/policy.py).
"""

from __future__ import annotations

import copy
import math

import numpy as np

from ssa_sim.ssa.avoidance import AvoidancePolicy, FrameInput, FrameOutcome, PolicyContext
from ssa_sim.ssa.policy import AGENT, CLEAR, Decision, RotorcraftPolicy, RuleHooks
from ssa_sim.state import NavCommand

NAN = math.nan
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
        return FrameOutcome(d.ascend, d.refused_uncertain, d.gated, None, theta_r)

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
