"""Synthetic, kinematically consistent trajectories to exercise sensors and estimator without a vehicle.

Attitude and velocity histories are given as piecewise-linear knots; body rates follow from the Euler
angle rates and the specific force from f_body = R_body_from_enu (a_enu - g_enu), so the sensors see a
physically consistent motion. Two families:
- "fixed_wing": airspeed, bank and flight-path knots; coordinated turns (yaw rate g tan(roll) / V) and a
  constant angle of attack between pitch and flight path.
- "helicopter": pitch knots that drive the horizontal acceleration (a = -g tan(pitch) forward: pitch
  down to speed up, back to brake), yaw knots, climb-rate knots.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.frames import G0, rot_enu_from_body
from ssa_sim.state import VehicleState

_D = math.pi / 180.0


def _knots(t: np.ndarray, knots: list[tuple[float, float]]) -> np.ndarray:
    kt, kv = zip(*knots, strict=True)
    return np.interp(t, kt, kv)


def _assemble(t, roll, pitch, yaw, vel, start) -> list[VehicleState]:
    dt = t[1] - t[0]
    droll, dpitch = np.gradient(roll, dt), np.gradient(pitch, dt)
    dyaw = np.gradient(np.unwrap(yaw), dt)
    p = droll - dyaw * np.sin(pitch)
    q = dpitch * np.cos(roll) + dyaw * np.sin(roll) * np.cos(pitch)
    r = -dpitch * np.sin(roll) + dyaw * np.cos(roll) * np.cos(pitch)
    acc = np.gradient(vel, dt, axis=0)
    pos = np.asarray(start, dtype=float) + np.concatenate(
        [np.zeros((1, 3)), np.cumsum(0.5 * (vel[1:] + vel[:-1]) * dt, axis=0)]
    )
    g = np.array([0.0, 0.0, -G0])
    out = []
    for k in range(len(t)):
        r_wb = rot_enu_from_body(roll[k], pitch[k], yaw[k])
        f = r_wb.T @ (acc[k] - g)
        out.append(
            VehicleState(
                time_s=float(t[k]),
                position_enu_m=pos[k].copy(),
                velocity_enu_mps=vel[k].copy(),
                roll_rad=float(roll[k]),
                pitch_rad=float(pitch[k]),
                yaw_rad=float((yaw[k] + math.pi) % (2 * math.pi) - math.pi),
                body_rates_radps=np.array([p[k], q[k], r[k]]),
                specific_force_body_mps2=f,
                airspeed_mps=float(np.linalg.norm(vel[k])),
            )
        )
    return out


def fixed_wing_trajectory(
    duration_s: float,
    physics_hz: float,
    speed_knots,
    bank_knots_deg,
    gamma_knots_deg=((0.0, 0.0),),
    alpha_deg: float = 3.0,
    yaw0: float = 0.0,
    start=(0.0, 0.0, 50.0),
) -> list[VehicleState]:
    t = np.arange(int(round(duration_s * physics_hz))) / physics_hz
    v = _knots(t, list(speed_knots))
    roll = _knots(t, [(a, b * _D) for a, b in bank_knots_deg])
    gamma = _knots(t, [(a, b * _D) for a, b in gamma_knots_deg])
    yaw = yaw0 + np.concatenate([[0.0], np.cumsum(G0 * np.tan(roll[:-1]) / v[:-1])]) / physics_hz
    pitch = gamma + alpha_deg * _D
    vel = np.stack(
        [v * np.cos(gamma) * np.sin(yaw), v * np.cos(gamma) * np.cos(yaw), v * np.sin(gamma)], axis=1
    )
    return _assemble(t, roll, pitch, yaw, vel, start)


def helicopter_trajectory(
    duration_s: float,
    physics_hz: float,
    pitch_knots_deg,
    yaw_knots_deg=((0.0, 0.0),),
    climb_knots=((0.0, 0.0),),
    roll_knots_deg=((0.0, 0.0),),
    start=(0.0, 0.0, 20.0),
) -> list[VehicleState]:
    t = np.arange(int(round(duration_s * physics_hz))) / physics_hz
    pitch = _knots(t, [(a, b * _D) for a, b in pitch_knots_deg])
    roll = _knots(t, [(a, b * _D) for a, b in roll_knots_deg])
    yaw = _knots(t, [(a, b * _D) for a, b in yaw_knots_deg])
    fwd_acc = -G0 * np.tan(pitch)
    side_acc = G0 * np.tan(roll)
    u = np.concatenate([[0.0], np.cumsum(fwd_acc[:-1])]) / physics_hz
    w = np.concatenate([[0.0], np.cumsum(side_acc[:-1])]) / physics_hz
    vz = _knots(t, list(climb_knots))
    ve = u * np.sin(yaw) + w * np.cos(yaw)
    vn = u * np.cos(yaw) - w * np.sin(yaw)
    return _assemble(t, roll, pitch, yaw, np.stack([ve, vn, vz], axis=1), start)


def scenario(name: str, physics_hz: float = 120.0) -> list[VehicleState]:
    """Named test scenarios: level, banked_turn, acceleration (helicopter), pattern (fixed wing)."""
    if name == "level":
        return fixed_wing_trajectory(60.0, physics_hz, [(0, 12.0)], [(0, 0.0)])
    if name == "banked_turn":
        return fixed_wing_trajectory(
            90.0,
            physics_hz,
            [(0, 12.0)],
            [(0, 0.0), (10, 0.0), (13, 25.0), (50, 25.0), (53, -20.0), (80, -20.0), (83, 0.0)],
        )
    if name == "acceleration":
        return helicopter_trajectory(
            90.0,
            physics_hz,
            [
                (0, 0.0),
                (10, 0.0),
                (11, -10.0),
                (16, -10.0),
                (17, 0.0),
                (40, 0.0),
                (41, 12.0),
                (46, 12.0),
                (47, 0.0),
                (60, 0.0),
                (61, -8.0),
                (65, -8.0),
                (66, 0.0),
            ],
            yaw_knots_deg=[(0, 30.0), (50, 30.0), (55, 90.0)],
            climb_knots=[(0, 0.0), (20, 0.0), (22, 2.0), (30, 2.0), (32, 0.0)],
        )
    if name == "pattern":
        return fixed_wing_trajectory(
            120.0,
            physics_hz,
            [(0, 12.0), (20, 12.0), (25, 15.0), (60, 15.0), (65, 11.0)],
            [
                (0, 0.0),
                (10, 0.0),
                (12, 20.0),
                (30, 20.0),
                (32, 0.0),
                (70, 0.0),
                (72, -25.0),
                (90, -25.0),
                (92, 0.0),
            ],
            gamma_knots_deg=[(0, 0.0), (40, 0.0), (42, 8.0), (55, 8.0), (57, -5.0), (65, -5.0), (67, 0.0)],
        )
    raise ValueError(f"unknown scenario {name!r}")
