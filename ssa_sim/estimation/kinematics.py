"""Euler-angle kinematics and the GPS-course yaw update shared by both attitude filters (the 15-state INS
EKF and the decoupled one).

Both keep [roll, pitch, yaw, gyro bias p, q, r] as their first six states.
"""

from __future__ import annotations

import math

import numpy as np

ROLL, PITCH, YAW, BP, BQ, BR = range(6)
MAX_PITCH = math.radians(85.0)
_MIN_COS_PITCH = 0.087  # keep away from the Euler singularity at +-90 deg

# (row, col) of the time-varying attitude entries of the Jacobian, in the order euler_predict returns them
ATTITUDE_JAC_ENTRIES = [
    (ROLL, ROLL), (ROLL, PITCH), (ROLL, BP), (ROLL, BQ), (ROLL, BR),
    (PITCH, ROLL), (PITCH, BQ), (PITCH, BR),
    (YAW, ROLL), (YAW, PITCH), (YAW, BQ), (YAW, BR),
]  # fmt: skip


def wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def angle_residual(z: np.ndarray, hz: np.ndarray) -> np.ndarray:
    """Measurement residual whose first component is an angle."""
    y = z - hz
    y[0] = wrap(float(y[0]))
    return y


def euler_predict(x: np.ndarray, gyro: np.ndarray, dt: float, decay: float, rates: np.ndarray) -> tuple:
    """One prediction step of x[:6] in place: Euler-angle kinematics on the bias-corrected gyro rates
    (written into `rates`), Gauss-Markov bias decay.

    Returns ((phi, theta, psi) before the step, (sin theta, clamped cos theta), the 12 Jacobian entries
    in ATTITUDE_JAC_ENTRIES order). Plain floats: numpy scalar arithmetic is several times slower here.
    """
    phi, theta, psi, bp, bq, br = x[:6].tolist()
    g0, g1, g2 = gyro.tolist()
    p, q, r = g0 - bp, g1 - bq, g2 - br
    rates[0], rates[1], rates[2] = p, q, r
    sphi, cphi = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    if cth < _MIN_COS_PITCH:
        cth = _MIN_COS_PITCH
    tth = sth / cth
    qs_rc = q * sphi + r * cphi
    qc_rs = q * cphi - r * sphi
    jac = [
        1.0 + dt * qc_rs * tth, dt * qs_rc / (cth * cth), -dt, -dt * sphi * tth, -dt * cphi * tth,
        -dt * qs_rc, -dt * cphi, dt * sphi,
        dt * qc_rs / cth, dt * qs_rc * sth / (cth * cth), -dt * sphi / cth, -dt * cphi / cth,
    ]  # fmt: skip
    x[:6] = (
        wrap(phi + dt * (p + qs_rc * tth)),
        min(MAX_PITCH, max(-MAX_PITCH, theta + dt * qc_rs)),
        wrap(psi + dt * qs_rc / cth),
        bp * decay,
        bq * decay,
        br * decay,
    )
    return (phi, theta, psi), sth, jac


def course_update(
    ekf, h_yaw: np.ndarray, course: float, std: float, yaw_then: float, initialised: bool
) -> bool:
    """Yaw update of `ekf` (yaw at state YAW, measured by the row `h_yaw`) from a GPS course valid when the
    yaw estimate was `yaw_then`; returns whether it was used. Not `initialised`: the yaw is set to it.

    A course far from the heading (flying backwards or sideways) fails a 3-sigma Mahalanobis gate and is
    not used; a yaw that drifted in a long hover has a large P and passes the gate again.
    """
    x = ekf.x
    # the course is old: move it forward by the yaw change since it was valid
    z = wrap(course + (x[YAW] - yaw_then))
    if not initialised:
        x[YAW] = z
        ekf.P[YAW, :] = 0.0
        ekf.P[:, YAW] = 0.0
        ekf.P[YAW, YAW] = std * std
        return True
    innov = wrap(z - x[YAW])
    if innov * innov > 9.0 * (ekf.P[YAW, YAW] + std * std):
        return False
    ekf.update(np.array([z]), lambda _x: h_yaw, lambda _x: _x[YAW:YAW + 1],
               R=np.array([[std * std]]), residual=angle_residual)  # fmt: skip
    ekf.x[YAW] = wrap(ekf.x[YAW])
    return True
