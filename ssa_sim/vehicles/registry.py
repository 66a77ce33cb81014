"""The vehicle registry: kind -> VehicleSpec (factory, params model, default file, default avoidance).

    make_vehicle("helicopter", params=None, seed=0)

`VEHICLES` is the one place a vehicle kind is spelled: the experiment schema, the CLI choices and the
parameter files are checked against it. A new airframe is one `register_vehicle(VehicleSpec(...))`,
from a user's script too (tests/vehicles/test_vehicle_contract.py runs the contract over every entry).

Every vehicle has the same life cycle and attributes:
    initial_state(position_enu, yaw_rad, speed_mps) -> VehicleState   # the start the vehicle flies from
    reset(initial: VehicleState) -> VehicleState
    step(cmd: NavCommand, nav, dt_s) -> VehicleState   # nav: the state the autopilot believes
    state                                               # the true VehicleState
    teleport(position_enu) -> VehicleState              # back in the air after a crash
    theta_max_rad(alpha_rad) -> float                   # pitch the vehicle can hold climbing
    climb_rate_max_mps                                  # the autopilot's climb-rate limit
    min_speed_mps                                       # slowest it can fly (0: it hovers)
    physics_hz, body_radius_m, kind, params
`nav` is any object with position_enu_m, velocity_enu_mps, roll_rad, pitch_rad, yaw_rad and
body_rates_radps (the estimator's output, or a VehicleState).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ssa_sim.config import StrictModel, deep_merge, load_yaml, parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.state import NavCommand, VehicleState
from ssa_sim.vehicles.params import (
    AIRCRAFT_DIR,
    FixedWingParams,
    HelicopterParams,
    VehicleParams,
    check_fixed_wing_fields,
)


class Vehicle(Protocol):
    kind: str
    physics_hz: float
    body_radius_m: float
    params: Any

    @property
    def state(self) -> VehicleState: ...

    @property
    def climb_rate_max_mps(self) -> float: ...

    @property
    def min_speed_mps(self) -> float: ...

    def initial_state(self, position_enu: np.ndarray, yaw_rad: float, speed_mps: float) -> VehicleState: ...

    def reset(self, initial: VehicleState) -> VehicleState: ...

    def step(self, cmd: NavCommand, nav: Any, dt_s: float) -> VehicleState: ...

    def teleport(self, position_enu: np.ndarray) -> VehicleState: ...

    def theta_max_rad(self, alpha_rad: float) -> float: ...


@dataclass(frozen=True)
class VehicleSpec:
    """One registered vehicle kind.

    factory(params, params_file, seed) builds it; params_model parses its parameter file; default_policy
    is the avoidance policy (ssa_sim.policies.registry) it flies when the experiment names none; field_check,
    if given, runs cross-field checks on the raw file data first (so an error names the field);
    flown_defaults are the experiment keys the `flown` preset fills in for this kind (ssa_sim.sim.presets;
    docs/defaults.md gives the run behind each value)."""

    kind: str
    factory: Callable[[Any, Path, int], Vehicle]
    params_model: type[StrictModel]
    default_file: Path
    default_policy: str
    field_check: Callable[[dict, Any], None] | None = None
    flown_defaults: dict[str, Any] = field(default_factory=dict)


def _fixed_wing(params: FixedWingParams, params_file: Path, seed: int) -> Vehicle:
    from ssa_sim.vehicles.fixed_wing import FixedWing  # imports jsbsim: only when asked for

    return FixedWing(params, params_file, seed)


def _helicopter(params: HelicopterParams, params_file: Path, seed: int) -> Vehicle:  # noqa: ARG001
    from ssa_sim.vehicles.helicopter import Helicopter

    return Helicopter(params, seed)


VEHICLES: dict[str, VehicleSpec] = {}


def register_vehicle(spec: VehicleSpec) -> VehicleSpec:
    """Add (or replace) a vehicle kind."""
    VEHICLES[spec.kind] = spec
    return spec


_HELICOPTER_FLOWN = {
    "duration_s": 3600.0,
    # clearance 4 m, not the paper-table files' 2 m: those fly a bias-free GPS, the default GPS
    # wanders ~2 m (1 sigma) in height, and a top just cleared is then clipped (docs/defaults.md).
    # horizon band 0.5 deg + 2 sigma of the attitude estimate: the bf_tree's non-sky row at the horizon
    # and the estimate's error put a full row (16 px > tau_b) of open ground above the projected
    # horizon; without the band it climbed 10 -> 74 m over the empty open field (docs/defaults.md).
    "ssa": {
        "filter_tau_s": 1.0,
        "filter_rise_tau_s": 0.2,
        "tau_b_px": 15.0,
        "clearance_m": 4.0,
        "horizon_band_deg": 0.5,
        "horizon_band_sigmas": 2.0,
    },
    "camera": {"offset_body_m": [0.15, 0.0, 0.45]},
}
_FIXED_WING_FLOWN = {
    "duration_s": 3600.0,
    "cruise_speed_mps": 12.0,
    "vehicle": {"params": {"autopilot": {"altitude": {"descent_max_mps": 0.5}}}},
    "mission": {"settle": False, "reach_radius_m": 30.0},
    "ssa": {
        "fixed_wing": {
            "raise_mode": "to_aircraft_height",
            "raise_min_lead_m": 10.0,
            "raise_lead_max_m": 20.0,
            "attitude_settle_s": 1.0,
        }
    },
}
register_vehicle(
    VehicleSpec(
        "helicopter",
        _helicopter,
        HelicopterParams,
        AIRCRAFT_DIR / "helicopter.yaml",
        "ascend",
        flown_defaults=_HELICOPTER_FLOWN,
    )
)
register_vehicle(
    VehicleSpec("fixed_wing", _fixed_wing, FixedWingParams, AIRCRAFT_DIR / "easystar" / "params.yaml",
                "raise_waypoint", check_fixed_wing_fields, _FIXED_WING_FLOWN)
)  # fmt: skip


def vehicle_spec(kind: object, source: Any = None, field: str | None = "vehicle.kind") -> VehicleSpec:
    """The spec of `kind`; ConfigError naming the known kinds otherwise."""
    spec = VEHICLES.get(kind) if isinstance(kind, str) else None
    if spec is None:
        raise ConfigError(source, field, f"unknown vehicle {kind!r} (known: {', '.join(sorted(VEHICLES))})")
    return spec


def load_vehicle_params(
    path: str | Path, overrides: dict[str, Any] | None = None, kind: str | None = None
) -> VehicleParams:
    """Parse a vehicle parameter file (kind from its `vehicle:` key, or `kind`), with optional overrides."""
    path = Path(path)
    data = load_yaml(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(path, None, f"expected a mapping, got {type(data).__name__}")
    source: str | Path = path
    if overrides:
        if not isinstance(overrides, dict):
            raise ConfigError(path, "vehicle.params", "overrides must be a mapping")
        data = deep_merge(data, overrides)
        source = f"{path} (with overrides)"
    file_kind = data.get("vehicle", kind)
    if kind is not None and file_kind != kind:
        raise ConfigError(source, "vehicle", f"file describes {file_kind!r}, expected {kind!r}")
    spec = vehicle_spec(file_kind, source, "vehicle")
    if spec.field_check is not None:
        spec.field_check(data, source)
    params = parse_model(spec.params_model, data, source)
    return params  # type: ignore[return-value]


def make_vehicle(
    kind: str, params: str | Path | dict[str, Any] | StrictModel | None = None, seed: int = 0
) -> Vehicle:
    """Build a vehicle.

    params: None (the kind's shipped file), a path to a parameter file, a dict of overrides merged onto
    the shipped file, or a parsed params model. Unknown kinds and bad files raise ConfigError naming the
    file and field.
    """
    spec = vehicle_spec(kind)
    if params is None or isinstance(params, dict):
        p_file = spec.default_file
        parsed = load_vehicle_params(p_file, overrides=params or None, kind=kind)
    elif isinstance(params, (str, Path)):
        p_file = Path(params)
        parsed = load_vehicle_params(p_file, kind=kind)
    elif isinstance(params, spec.params_model):
        p_file, parsed = spec.default_file, params
    else:
        raise TypeError(f"params for {kind!r} must be None, a path, a dict or {spec.params_model.__name__}")
    return spec.factory(parsed, p_file, int(seed))


def vehicle_from_file(path: str | Path, seed: int = 0) -> Vehicle:
    """Build the vehicle a parameter file describes (its `vehicle:` key)."""
    parsed = load_vehicle_params(path)
    return VEHICLES[parsed.vehicle].factory(parsed, Path(path), int(seed))
