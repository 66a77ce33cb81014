"""The avoidance-policy interface (`ssa.policy` in an experiment; the registry is policies/registry.py).

The loop (ssa_sim.sim.core) knows no policy kind: on every camera frame it hands the policy a
`FrameInput` and gets a `FrameOutcome`; between frames it asks for the autopilot's `NavCommand`; it tells
the policy about waypoints, respawns and crashes. A policy writes its own events through `ctx.emit`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ssa_sim.state import NavCommand

NAN = math.nan


@dataclass
class PolicyContext:
    """What a policy may use: the resolved experiment, the vehicle, the mission, the world, the SSA
    perception and the camera frame interval; `emit(time_s, kind, position, detail)` records an event."""

    cfg: Any  # ExperimentConfig
    vehicle: Any
    mission: Any
    world: Any
    perception: Any
    camera_dt_s: float
    emit: Callable[[float, str, np.ndarray | None, str], None]


@dataclass
class FrameInput:
    """One camera frame as the policy sees it. `state` is the true state (for logs and explanations only:
    a policy decides on `est`); `armed` is False before avoidance_after_s or with avoidance off; `action`
    is an agent's action when the loop is driven from outside (ssa_sim.envs), else None."""

    time_s: float
    state: Any
    est: Any
    detection: Any
    armed: bool
    action: Any = None


@dataclass
class FrameOutcome:
    """climbing: the policy is avoiding (climbing, raising the waypoint); refused: a detection was dropped
    as too uncertain; gated: dropped by the attitude window; adc: the fixed wing's link counts (or None);
    theta_r_rad: the relative pitch of the highest obstacle pixel (NaN if none)."""

    climbing: bool = False
    refused: bool = False
    gated: bool = False
    adc: tuple[int, int] | None = None
    theta_r_rad: float = NAN


class AvoidancePolicy:
    """Base class: the hooks the loop calls. Subclasses override what they need."""

    name = "base"
    #: recompute the NavCommand on every physics tick (not only at frames and mission events)
    command_each_tick = False
    #: the plot of the camera signal against this threshold (fixed wing: ADC counts); None = no plot
    signal_threshold: float | None = None

    def __init__(self, ctx: PolicyContext):
        self.ctx = ctx

    @classmethod
    def fits(cls, vehicle, ssa_cfg) -> str | None:  # noqa: ARG003
        """None when the policy can fly `vehicle` with these SSA settings, else why not."""
        return None

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        raise NotImplementedError

    def preview(self, frame: FrameInput) -> bool:
        """The avoid / go-on decision the policy would take on `frame`, without changing its state (what
        ssa_sim.envs' SSA baseline agent plays)."""
        raise NotImplementedError

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        return NavCommand(target_enu_m, cruise_speed_mps, None)

    def height_ref_m(self, cmd: NavCommand | None) -> float:
        """The height the guidance is flying to (logged as height_ref_m)."""
        return self.ctx.mission.height_ref_m

    def on_waypoint(self, index: int, forced_height: bool) -> None:
        """A waypoint became active; forced_height: it forces a height (the stars of Fig. 9)."""

    def on_respawn(self, height_m: float) -> None:
        """The vehicle was put back at `height_m` after a crash."""

    def crash_detail(self, time_s: float, obstacle: str) -> str:
        """Text appended to the crash event's detail (it may emit events of its own first)."""
        return ""

    def summary(self) -> dict:
        """Extra keys of summary.json."""
        return {}
