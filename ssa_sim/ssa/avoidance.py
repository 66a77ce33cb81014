"""The avoidance-policy interface and its registry (`ssa.policy` in an experiment).

The loop (ssa_sim.sim.core) knows no policy kind: on every camera frame it hands the policy a
`FrameInput` and gets a `FrameOutcome`; between frames it asks for the autopilot's `NavCommand`; it tells
the policy about waypoints, respawns and crashes. A policy writes its own events through `ctx.emit`.

    POLICIES["ascend"]          rotorcraft: climb over what protrudes, hold the height (ssa/ascend.py)
    POLICIES["raise_waypoint"]  fixed wing: one-way ADC link, waypoint raising, theta_r crash
                                explanation (ssa/raise_waypoint.py)
    POLICIES["agent_steer"]     an outside agent's heading and climb (ssa/steer.py, for ssa_sim.envs)
    POLICIES["deviate"]         rotorcraft: steer around what blocks the path, at the mission height
    POLICIES["ascend_or_deviate"]  rotorcraft: climb when obstacles fill many directions, else deviate
                                (both ssa/deviate.py)
    POLICIES["envelope"]        fixed wing: climb what theta_lim allows, turn away from what it does not,
                                slow down while an obstacle is ahead (ssa/envelope.py)

`register_policy(name, cls)` adds one, from a user's script too (examples/custom_policy.py). The vehicle
spec names its default policy; `ssa.policy` overrides it, and `cls.fits(vehicle)` says whether it can fly
that vehicle.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ssa_sim.errors import ConfigError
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


POLICIES: dict[str, type[AvoidancePolicy]] = {}


_shipped_registered = False


def _register_shipped() -> None:
    # imported here: the shipped policies import this module for the base class
    global _shipped_registered
    if _shipped_registered:
        return
    _shipped_registered = True
    from ssa_sim.ssa.ascend import AscendPolicy
    from ssa_sim.ssa.deviate import AscendOrDeviatePolicy, DeviatePolicy
    from ssa_sim.ssa.envelope import EnvelopePolicy
    from ssa_sim.ssa.raise_waypoint import RaiseWaypointPolicy
    from ssa_sim.ssa.steer import AgentSteerPolicy

    for cls in (AscendPolicy, RaiseWaypointPolicy, AgentSteerPolicy, DeviatePolicy, AscendOrDeviatePolicy,
                EnvelopePolicy):  # fmt: skip
        POLICIES.setdefault(cls.name, cls)


def register_policy(name: str, cls: type[AvoidancePolicy]) -> type[AvoidancePolicy]:
    """Add (or replace) a policy under `name`."""
    _register_shipped()
    POLICIES[name] = cls
    return cls


def registered_policies() -> dict[str, type[AvoidancePolicy]]:
    _register_shipped()
    return dict(POLICIES)


def policy_class(name: str | None, vehicle_kind: str, source: Any = None) -> type[AvoidancePolicy]:
    """The class `ssa.policy` names (None: the vehicle's default); ConfigError naming the field if unknown."""
    from ssa_sim.vehicles.registry import vehicle_spec

    _register_shipped()
    name = name or vehicle_spec(vehicle_kind, source).default_policy
    cls = POLICIES.get(name)
    if cls is None:
        raise ConfigError(source, "ssa.policy", f"unknown policy {name!r} (one of {', '.join(POLICIES)})")
    return cls


def make_policy(name: str | None, ctx: PolicyContext, source: Any = None) -> AvoidancePolicy:
    kind = ctx.cfg.vehicle.kind
    cls = policy_class(name, kind, source)
    why = cls.fits(ctx.vehicle, ctx.cfg.ssa)
    if why is not None:
        raise ConfigError(source, "ssa.policy", f"{cls.name!r} cannot fly the {kind}: {why}")
    return cls(ctx)


@dataclass(frozen=True)
class VehicleLimits:
    """What `fits` reads of a vehicle, taken from its parameters without building it (JSBSim)."""

    kind: str
    min_speed_mps: float
    climb_rate_max_mps: float


def vehicle_limits(kind: str, params: Any) -> VehicleLimits:
    """The limits of a vehicle of `kind` with these parameters: a fixed-wing autopilot's stall floor and
    climb clip, a rotorcraft's climb limit (it hovers: minimum speed 0)."""
    ap = getattr(params, "autopilot", None)
    if ap is not None:  # an airframe with a fixed-wing autopilot (the same fields as the vehicle's)
        return VehicleLimits(kind, float(ap.stall.v_min_mps), float(ap.altitude.climb_max_mps))
    return VehicleLimits(kind, 0.0, float(params.climb_max_mps))


def check_policy_fit(cfg: Any, params: Any, source: Any = None) -> type[AvoidancePolicy]:
    """At load: the policy `ssa.policy` names exists and fits the vehicle these params describe, else a
    ConfigError naming the experiment file and `ssa.policy` (what make_policy checks again at build)."""
    kind = cfg.vehicle.kind
    cls = policy_class(cfg.ssa.policy, kind, source)
    why = cls.fits(vehicle_limits(kind, params), cfg.ssa)
    if why is not None:
        raise ConfigError(source, "ssa.policy", f"{cls.name!r} cannot fly the {kind}: {why}")
    return cls
