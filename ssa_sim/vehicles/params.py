"""Vehicle parameter files (pydantic, strict): aircraft/easystar/params.yaml and aircraft/helicopter.yaml.

Every vehicle file names its kind in `vehicle:`; `load_vehicle_params` (ssa_sim.vehicles.registry)
dispatches on it. Overrides (a
dict, e.g. an experiment's `vehicle.params`) are deep-merged onto the file before validation, so a bad
override is reported with the field it names. SI units and radians throughout (degrees in comments).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from ssa_sim.config import DATA_ROOT, StrictModel, parse_model
from ssa_sim.errors import ConfigError

# Repository root / aircraft: where the shipped parameter files live.
AIRCRAFT_DIR = DATA_ROOT / "aircraft"

Pos = Field(gt=0.0)
NonNeg = Field(ge=0.0)


# ---- fixed wing ----------------------------------------------------------------------------------
class GeoOrigin(StrictModel):
    """Where ENU (0, 0, 0) is on the JSBSim globe: the world's ground plane is h = alt_msl_m."""

    lat_rad: float = Field(0.9076, ge=-1.5, le=1.5)  # 52.0 deg N (Delft)
    lon_rad: float = Field(0.0763, ge=-math.pi, le=math.pi)  # 4.37 deg E
    alt_msl_m: float = Field(0.0, ge=-400.0, le=8000.0)


class AirspeedLoop(StrictModel):
    """Airspeed by throttle (PI), with a climb feed-forward: throttle += climb_ff * commanded climb rate."""

    kp_per_mps: float = Field(0.10, ge=0.0)
    ki_per_m: float = Field(0.03, ge=0.0)
    climb_ff_per_mps: float = Field(0.06, ge=0.0)
    throttle_min: float = Field(0.0, ge=0.0, le=1.0)
    throttle_max: float = Field(1.0, gt=0.0, le=1.0)


class AltitudeLoop(StrictModel):
    """Altitude -> climb-rate command (P, clipped), climb rate -> pitch (PI + flight-path feed-forward)."""

    k_climb_per_s: float = Field(0.4, gt=0.0)
    climb_max_mps: float = Field(2.5, gt=0.0)
    descent_max_mps: float = Field(2.5, gt=0.0)
    kp_pitch_per_mps: float = Field(0.06, ge=0.0)
    ki_pitch_per_m: float = Field(0.03, ge=0.0)
    pitch_min_rad: float = Field(-0.35, le=0.0)  # -20 deg
    pitch_max_rad: float = Field(0.35, ge=0.0)  # +20 deg
    turn_pitch_gain: float = Field(1.0, ge=0.0)  # extra pitch x (1/cos(roll) - 1) x trim pitch in turns


class PitchLoop(StrictModel):
    """Pitch -> elevator (normalised, +1 = full nose up): PD on pitch and pitch rate."""

    kp_per_rad: float = Field(2.0, ge=0.0)
    kd_per_radps: float = Field(0.25, ge=0.0)


class LateralLoop(StrictModel):
    """Course -> bank command (P, clipped at bank_max_rad) -> yaw-rate command -> rudder.

    There are no ailerons: the rudder yaws the aircraft, the sideslip rolls it through the dihedral.
    The inner loop is on yaw rate (it damps the dutch roll); its command is the coordinated turn rate
    of the bank command plus k_rate x bank error, minus kd_roll x roll rate.
    """

    k_bank_per_rad: float = Field(0.9, ge=0.0)
    bank_max_rad: float = Field(0.45, gt=0.0, lt=1.2)  # 26 deg
    k_rate_per_s: float = Field(1.0, ge=0.0)  # yaw-rate command (rad/s) per rad of bank error
    kd_roll: float = Field(0.5, ge=0.0)  # yaw-rate command per rad/s of roll rate
    k_rudder_per_radps: float = Field(1.0, ge=0.0)  # rudder (normalised) per rad/s of yaw-rate error


class StallProtection(StrictModel):
    """Below v_min_mps (or above alpha_max_rad) the pitch command is pushed down and the throttle opened."""

    v_min_mps: float = Field(8.0, gt=0.0)
    alpha_max_rad: float = Field(0.17, gt=0.0)  # 10 deg, below the 13.8 deg stall
    pitch_per_mps: float = Field(0.06, ge=0.0)  # pitch reduction per m/s below v_min
    pitch_recover_rad: float = Field(-0.10, le=0.0)  # pitch command floor during recovery


class Actuators(StrictModel):
    """First-order servo and motor lags (simulated in Python ahead of JSBSim's inputs)."""

    servo_tau_s: float = Field(0.05, ge=0.0)
    motor_tau_s: float = Field(0.10, ge=0.0)


class FixedWingAutopilotParams(StrictModel):
    airspeed: AirspeedLoop = AirspeedLoop()
    altitude: AltitudeLoop = AltitudeLoop()
    pitch: PitchLoop = PitchLoop()
    lateral: LateralLoop = LateralLoop()
    stall: StallProtection = StallProtection()
    actuators: Actuators = Actuators()


class FixedWingParams(StrictModel):
    vehicle: Literal["fixed_wing"] = "fixed_wing"
    aircraft_xml: str = "easystar.xml"  # relative to the parameter file's folder
    physics_hz: float = Field(120.0, gt=0.0, le=2000.0)
    body_radius_m: float = Field(0.69, gt=0.0)  # half the 1.37 m span
    trim_airspeed_mps: float = Field(12.0, gt=0.0)
    origin: GeoOrigin = GeoOrigin()
    autopilot: FixedWingAutopilotParams = FixedWingAutopilotParams()

    def inconsistency(self) -> tuple[str, str] | None:
        """(field, message) of the first cross-field contradiction, or None."""
        a = self.autopilot
        if a.airspeed.throttle_min >= a.airspeed.throttle_max:
            return (
                "autopilot.airspeed.throttle_min",
                f"must be below throttle_max ({a.airspeed.throttle_max:g})",
            )
        if a.stall.v_min_mps >= self.trim_airspeed_mps:
            return (
                "autopilot.stall.v_min_mps",
                f"must be below trim_airspeed_mps ({self.trim_airspeed_mps:g})",
            )
        return None

    @model_validator(mode="after")
    def _check(self) -> FixedWingParams:
        bad = self.inconsistency()
        if bad is not None:
            raise ValueError(f"{bad[0]} {bad[1]}")
        return self


class _FixedWingFields(FixedWingParams):
    """FixedWingParams without the cross-field validator (to report those errors with their field)."""

    @model_validator(mode="after")
    def _check(self) -> FixedWingParams:
        return self


def check_fixed_wing_fields(data: dict, source) -> None:
    """Cross-field checks before the full parse, so that the error names the field, not "(top level)"."""
    bad = parse_model(_FixedWingFields, data, source).inconsistency()
    if bad is not None:
        raise ConfigError(source, bad[0], bad[1])


# ---- helicopter ----------------------------------------------------------------------------------
class HelicopterParams(StrictModel):
    """Kinematic rotorcraft: first-order attitude, acceleration by tilting the thrust vector."""

    vehicle: Literal["helicopter"] = "helicopter"
    physics_hz: float = Field(120.0, gt=0.0, le=2000.0)
    body_radius_m: float = Field(0.45, gt=0.0)
    attitude_tau_s: float = Field(0.15, gt=0.0)  # roll/pitch follow their command with this lag
    tilt_max_rad: float = Field(0.35, gt=0.0, lt=1.4)  # 20 deg
    tilt_rate_max_radps: float = Field(1.5, gt=0.0)
    climb_max_mps: float = Field(2.5, gt=0.0)
    descent_max_mps: float = Field(1.5, gt=0.0)
    vertical_accel_max_mps2: float = Field(3.0, gt=0.0)
    yaw_rate_max_radps: float = Field(0.8, gt=0.0)
    k_yaw_per_s: float = Field(1.5, gt=0.0)
    k_velocity_per_s: float = Field(0.8, gt=0.0)  # horizontal acceleration per m/s of speed error
    k_position_per_s: float = Field(0.4, gt=0.0)  # arrival: speed <= k_position x distance
    k_height_per_s: float = Field(0.8, gt=0.0)  # climb-rate command per metre of height error
    k_climb_per_s: float = Field(2.0, gt=0.0)  # vertical acceleration per m/s of climb-rate error
    drag_per_s: float = Field(0.12, ge=0.0)  # linear drag: a = -drag x velocity (air-relative)
    yaw_gate_rad: float = Field(0.6, gt=0.0)  # advance only as the nose comes round: yaw first
    arrive_radius_m: float = Field(1.5, gt=0.0)  # inside it, hold the yaw (no spinning over a point)


VehicleParams = FixedWingParams | HelicopterParams


def aircraft_xml_path(params: FixedWingParams, params_file: Path) -> Path:
    """The JSBSim aircraft file named by `params`, relative to the parameter file; ConfigError if absent."""
    xml = (params_file.parent / params.aircraft_xml).resolve()
    if not xml.is_file():
        raise ConfigError(params_file, "aircraft_xml", f"aircraft file not found: {xml}")
    if xml.parent.name != xml.stem:
        # JSBSim finds model <name> at <aircraft dir>/<name>/<name>.xml
        raise ConfigError(params_file, "aircraft_xml", f"must be <name>/<name>.xml, got {xml}")
    return xml
