"""String-keyed vehicle registry: make_vehicle('fixed_wing' | 'helicopter', params=None, seed=0).

Every vehicle has the same life cycle and attributes:
    reset(initial: VehicleState) -> VehicleState
    step(cmd: NavCommand, nav, dt_s) -> VehicleState   # nav: the state the autopilot believes
    state                                               # the true VehicleState
    teleport(position_enu) -> VehicleState              # back in the air after a crash
    theta_max_rad(alpha_rad) -> float                   # pitch the vehicle can hold climbing
    physics_hz, body_radius_m, kind
`nav` is any object with position_enu_m, velocity_enu_mps, roll_rad, pitch_rad, yaw_rad and
body_rates_radps (the estimator's output, or a VehicleState).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ssa_sim.vehicles.params import (
    DEFAULT_FILES,
    PARAM_MODELS,
    FixedWingParams,
    HelicopterParams,
    load_vehicle_params,
    unknown_vehicle,
)
from ssa_sim.vehicles.state import NavCommand, VehicleState


class Vehicle(Protocol):
    kind: str
    physics_hz: float
    body_radius_m: float

    @property
    def state(self) -> VehicleState: ...

    def reset(self, initial: VehicleState) -> VehicleState: ...

    def step(self, cmd: NavCommand, nav: Any, dt_s: float) -> VehicleState: ...

    def teleport(self, position_enu: np.ndarray) -> VehicleState: ...

    def theta_max_rad(self, alpha_rad: float) -> float: ...


def _fixed_wing(params: FixedWingParams, params_file: Path, seed: int) -> Vehicle:
    from ssa_sim.vehicles.fixed_wing import FixedWing  # imports jsbsim: only when asked for

    return FixedWing(params, params_file, seed)


def _helicopter(params: HelicopterParams, params_file: Path, seed: int) -> Vehicle:  # noqa: ARG001
    from ssa_sim.vehicles.helicopter import Helicopter

    return Helicopter(params, seed)


VEHICLES: dict[str, Callable[[Any, Path, int], Vehicle]] = {
    "fixed_wing": _fixed_wing,
    "helicopter": _helicopter,
}


def make_vehicle(
    kind: str,
    params: str | Path | dict[str, Any] | FixedWingParams | HelicopterParams | None = None,
    seed: int = 0,
) -> Vehicle:
    """Build a vehicle.

    params: None (the shipped file aircraft/easystar/params.yaml or aircraft/helicopter.yaml), a path
    to a parameter file, a dict of overrides merged onto the shipped file, or a parsed params model.
    Unknown kinds and bad files raise ConfigError naming the file and field.
    """
    if kind not in VEHICLES:
        raise unknown_vehicle(kind, None, "vehicle.kind")
    default = DEFAULT_FILES[kind]
    if params is None or isinstance(params, dict):
        p_file = default
        parsed = load_vehicle_params(default, overrides=params or None, kind=kind)
    elif isinstance(params, (str, Path)):
        p_file = Path(params)
        parsed = load_vehicle_params(p_file, kind=kind)
    elif isinstance(params, PARAM_MODELS[kind]):
        p_file, parsed = default, params
    else:
        raise TypeError(f"params for {kind!r} must be None, a path, a dict or {PARAM_MODELS[kind].__name__}")
    return VEHICLES[kind](parsed, p_file, int(seed))


def vehicle_from_file(path: str | Path, seed: int = 0) -> Vehicle:
    """Build the vehicle a parameter file describes (its `vehicle:` key)."""
    parsed = load_vehicle_params(path)
    return VEHICLES[parsed.vehicle](parsed, Path(path), int(seed))
