"""`ssa.policy: agent_steer` — an outside agent flies a heading offset and a climb rate (ssa_sim.envs).

action = (heading, climb) in [-1, 1]^2: the heading relative to the bearing to the active waypoint, in
units of `max_turn_rad`, and the climb rate in units of the vehicle's climb-rate limit. Without an action
(a plain `run`) it flies the mission and avoids nothing.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.frames import forward_enu
from ssa_sim.policies.base import AvoidancePolicy, FrameInput, FrameOutcome, PolicyContext
from ssa_sim.state import NavCommand

MAX_TURN_RAD = math.pi / 2  # full deflection: fly at right angles to the waypoint's bearing
LEAD_M = 50.0  # the steering target is this far ahead along the commanded heading
CLIMB_LEAD_S = 5.0  # and as high as the commanded climb rate reaches in this time


class AgentSteerPolicy(AvoidancePolicy):
    name = "agent_steer"

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        self.action = np.zeros(2)

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        det = frame.detection
        if frame.action is not None:
            self.action = np.clip(np.asarray(frame.action, dtype=float).reshape(2), -1.0, 1.0)
        theta_r = det.theta_r_centre_rad if det.theta_r_centre_rad is not None else math.nan
        return FrameOutcome(climbing=bool(self.action[1] > 0.0), theta_r_rad=theta_r)

    def preview(self, frame: FrameInput) -> bool:  # noqa: ARG002 - it never avoids on its own
        return False

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        heading, climb = float(self.action[0]), float(self.action[1])
        if heading == 0.0 and climb == 0.0:
            return NavCommand(np.asarray(target_enu_m, dtype=float), cruise_speed_mps, None)
        p = np.asarray(est.position_enu_m, dtype=float)
        d = np.asarray(target_enu_m, dtype=float)[:2] - p[:2]
        bearing = math.atan2(d[0], d[1]) + heading * MAX_TURN_RAD
        rate = climb * self.ctx.vehicle.climb_rate_max_mps
        xy = p[:2] + LEAD_M * forward_enu(bearing)[:2]
        return NavCommand(np.array([xy[0], xy[1], p[2] + rate * CLIMB_LEAD_S]), cruise_speed_mps, rate)
