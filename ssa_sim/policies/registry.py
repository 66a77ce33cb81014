"""The avoidance policies by name (`ssa.policy` in an experiment), and whether one can fly a vehicle.

    POLICIES["ascend"]          rotorcraft: climb over what protrudes, hold the height (ascend.py)
    POLICIES["raise_waypoint"]  fixed wing: one-way ADC link, waypoint raising, theta_r crash
                                explanation (raise_waypoint.py, adc_link.py)
    POLICIES["agent_steer"]     an outside agent's heading and climb (steer.py, for ssa_sim.envs)
    POLICIES["deviate"]         rotorcraft: steer around what blocks the path, at the mission height
                                (deviate.py)
    POLICIES["ascend_or_deviate"]  rotorcraft: climb when obstacles fill many directions, else deviate
                                (ascend_or_deviate.py)
    POLICIES["envelope"]        fixed wing: climb what theta_lim allows, turn away from what it does not,
                                slow down while an obstacle is ahead (envelope.py)

`register_policy(name, cls)` adds one, from a user's script too (examples/custom_policy.py). The vehicle
spec names its default policy; `ssa.policy` overrides it, and `cls.fits(vehicle)` says whether it can fly
that vehicle.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ssa_sim.errors import ConfigError
from ssa_sim.policies.ascend import AscendPolicy
from ssa_sim.policies.ascend_or_deviate import AscendOrDeviatePolicy
from ssa_sim.policies.base import AvoidancePolicy, PolicyContext
from ssa_sim.policies.deviate import DeviatePolicy
from ssa_sim.policies.envelope import EnvelopePolicy
from ssa_sim.policies.raise_waypoint import RaiseWaypointPolicy
from ssa_sim.policies.steer import AgentSteerPolicy
from ssa_sim.vehicles.registry import vehicle_spec

POLICIES: dict[str, type[AvoidancePolicy]] = {
    cls.name: cls
    for cls in (AscendPolicy, RaiseWaypointPolicy, AgentSteerPolicy, DeviatePolicy, AscendOrDeviatePolicy,
                EnvelopePolicy)
}  # fmt: skip


def register_policy(name: str, cls: type[AvoidancePolicy]) -> type[AvoidancePolicy]:
    """Add (or replace) a policy under `name`."""
    POLICIES[name] = cls
    return cls


def registered_policies() -> dict[str, type[AvoidancePolicy]]:
    return dict(POLICIES)


def policy_class(name: str | None, vehicle_kind: str, source: Any = None) -> type[AvoidancePolicy]:
    """The class `ssa.policy` names (None: the vehicle's default); ConfigError naming the field if unknown."""
    name = name or vehicle_spec(vehicle_kind, source).default_policy
    cls = POLICIES.get(name)
    if cls is None:
        raise ConfigError(source, "ssa.policy", f"unknown policy {name!r} (one of {', '.join(POLICIES)})")
    return cls


def make_policy(name: str | None, ctx: PolicyContext, source: Any = None) -> AvoidancePolicy:
    """Build the policy `ssa.policy` names (its fit was checked at load, by check_policy_fit)."""
    return policy_class(name, ctx.cfg.vehicle.kind, source)(ctx)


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
    ConfigError naming the experiment file and `ssa.policy` (the one check: make_policy trusts it)."""
    kind = cfg.vehicle.kind
    cls = policy_class(cfg.ssa.policy, kind, source)
    why = cls.fits(vehicle_limits(kind, params), cfg.ssa)
    if why is not None:
        raise ConfigError(source, "ssa.policy", f"{cls.name!r} cannot fly the {kind}: {why}")
    return cls
