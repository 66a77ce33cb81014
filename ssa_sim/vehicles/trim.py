"""Trim of the JSBSim aircraft, in Python: find alpha, motor and elevator that zero u', w' and q'.

JSBSim's own trimmer needs an engine to trim the throttle; ours is an external force, so we place
the aircraft with JsbsimFdm.initialise (airspeed V, flight-path angle gamma, wings level, theta =
alpha + gamma), evaluate the body accelerations with run_ic (no integration), and let
scipy.optimize.least_squares drive them to zero within the control bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ssa_sim.errors import SimulationError
from ssa_sim.vehicles import jsbsim_props as P
from ssa_sim.vehicles.jsbsim_fdm import JsbsimFdm


@dataclass(frozen=True)
class TrimResult:
    airspeed_mps: float
    gamma_rad: float
    alpha_rad: float
    theta_rad: float
    motor: float  # 0..1
    pitch_cmd: float  # normalised elevator command, + = nose up
    elevator_rad: float  # surface position, + = trailing edge down
    residual: float  # max |udot|, |wdot| (m/s^2) and |qdot| (rad/s^2) left


class TrimError(SimulationError):
    """No trim within the control limits (too slow, too steep, or a broken model)."""


def trim(fdm: JsbsimFdm, airspeed_mps: float, gamma_rad: float = 0.0, height_m: float = 100.0,
         tol: float = 1e-4) -> TrimResult:  # fmt: skip
    """Trim straight flight at `airspeed_mps` and flight-path angle `gamma_rad` (heading north)."""
    pos = np.array([0.0, 0.0, height_m])

    def residuals(x: np.ndarray) -> np.ndarray:
        alpha, motor, pitch = float(x[0]), float(x[1]), float(x[2])
        fdm.set_controls(pitch, 0.0, motor)
        theta = alpha + gamma_rad
        vel = airspeed_mps * np.array([0.0, math.cos(gamma_rad), math.sin(gamma_rad)])
        fdm.initialise(pos, vel, 0.0, theta, 0.0)
        ud, _, wd, _, qd, _ = fdm.body_accelerations()
        return np.array([ud, wd, 10.0 * qd])  # qdot weighted: ~0.1 rad/s^2 matters as much as 1 m/s^2

    sol = least_squares(residuals, x0=np.array([0.05, 0.5, 0.0]),
                        bounds=([-0.2, 0.0, -1.0], [0.35, 1.0, 1.0]), xtol=1e-12, ftol=1e-12, gtol=1e-12)  # fmt: skip
    res = residuals(sol.x)
    resid = float(np.max(np.abs(res * np.array([1.0, 1.0, 0.1]))))
    if resid > tol:
        raise TrimError(
            f"cannot trim at {airspeed_mps:.2f} m/s, gamma {math.degrees(gamma_rad):.1f} deg "
            f"(residual {resid:.2g}; alpha {sol.x[0]:.3f} rad, motor {sol.x[1]:.2f}, pitch {sol.x[2]:.2f})"
        )
    alpha, motor, pitch = (float(v) for v in sol.x)
    return TrimResult(
        airspeed_mps=float(airspeed_mps),
        gamma_rad=float(gamma_rad),
        alpha_rad=alpha,
        theta_rad=alpha + gamma_rad,
        motor=motor,
        pitch_cmd=pitch,
        elevator_rad=float(fdm.fdm[P.ELEVATOR_POS_RAD]),
        residual=resid,
    )
