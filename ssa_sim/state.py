"""State and command types shared by vehicles, sensors, estimator, SSA policies and the loop."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ssa_sim.frames import G0


def _vec3() -> np.ndarray:
    return np.zeros(3)


@dataclass
class VehicleState:
    """True state of a vehicle (SI units, ENU world frame, FRD body frame, radians)."""

    time_s: float = 0.0
    position_enu_m: np.ndarray = field(default_factory=_vec3)
    velocity_enu_mps: np.ndarray = field(default_factory=_vec3)
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    yaw_rad: float = 0.0  # heading, from north, clockwise
    body_rates_radps: np.ndarray = field(default_factory=_vec3)  # p, q, r about FRD axes
    specific_force_body_mps2: np.ndarray = field(
        default_factory=lambda: np.array([0.0, 0.0, -G0])
    )  # level, at rest: -g along body z
    airspeed_mps: float = 0.0
    alpha_rad: float = 0.0  # angle of attack (0 for the helicopter)

    @property
    def height_m(self) -> float:
        return float(self.position_enu_m[2])

    def copy(self) -> VehicleState:
        return VehicleState(
            self.time_s,
            self.position_enu_m.copy(),
            self.velocity_enu_mps.copy(),
            self.roll_rad,
            self.pitch_rad,
            self.yaw_rad,
            self.body_rates_radps.copy(),
            self.specific_force_body_mps2.copy(),
            self.airspeed_mps,
            self.alpha_rad,
        )


@dataclass(frozen=True)
class NavCommand:
    """What guidance asks of a vehicle's autopilot each tick.

    target_enu_m: the waypoint to fly to (x, y, z); its z is the height to hold.
    speed_mps: desired horizontal speed (helicopter) or airspeed (fixed wing).
    climb_rate_mps: when set, overrides height holding with this climb rate (SSA ascend).
    """

    target_enu_m: np.ndarray
    speed_mps: float
    climb_rate_mps: float | None = None
