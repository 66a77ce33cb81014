"""Attitude EKF (filterpy ExtendedKalmanFilter, as LeanEKF): gyros propagate, thermopiles / gravity / GPS course correct.

State x (7,): [roll, pitch, yaw (rad), gyro bias p, q, r (rad/s), IR contrast C (counts)].
- Prediction every tick: Euler-angle kinematics driven by the bias-corrected gyros; the biases are
  Gauss-Markov (decay with tau), the contrast a random walk.
- IR update (each IR sample): Paparazzi's thermopile model h = [C sin(roll), C sin(pitch),
  C cos(roll) cos(pitch)]; the top pair makes the contrast observable, so clouds changing C do not
  turn into attitude errors.
- Gravity update (optional, every n-th accelerometer sample): f - w x v_body ~ -g_body when not
  accelerating; the centripetal term w x v_body (with the navigation filter's velocity) is removed so a
  coordinated turn does not pull the roll to zero, and the update is gated on | |f| - g | and |w|.
- Course update (each GPS fix above `course_min_speed_mps`): yaw = atan2(v_east, v_north), compared
  with the yaw of `latency` ticks ago (the fix is that old). This is the paper's set-up: no
  magnetometer, heading from the GPS track (why the helicopter slows to 0.2 m/s, not 0, in section 4.1).
  In hover the yaw only integrates the gyro and its std grows; that is reported in attitude_std_rad.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.kinematics import ATTITUDE_JAC_ENTRIES, course_update, euler_predict
from ssa_sim.estimation.lean_ekf import LeanEKF
from ssa_sim.frames import G0

ROLL, PITCH, YAW, BP, BQ, BR, CONTRAST = range(7)
_JAC_FLAT = np.array([r * 7 + c for r, c in ATTITUDE_JAC_ENTRIES])  # into the 7x7 F


class _KinematicEKF(LeanEKF):
    """filterpy's EKF with a nonlinear state propagation (filterpy's default predict_x is F x + B u)."""

    def __init__(self, owner: AttitudeFilter):
        super().__init__(dim_x=7, dim_z=3)
        self._owner = owner

    def predict_x(self, u=0):
        self._owner._propagate(u)


class AttitudeFilter:
    """Roll, pitch, yaw, gyro biases and IR contrast at the physics rate."""

    def __init__(self, cfg: EstimatorConfig, physics_hz: float):
        self.cfg = cfg
        self.dt = 1.0 / float(physics_hz)
        self.ekf = _KinematicEKF(self)
        self._decay = math.exp(-self.dt / cfg.gyro_bias_tau_s)
        dt = self.dt
        q = np.zeros(7)
        q[ROLL : YAW + 1] = (cfg.gyro_noise_std_radps * dt) ** 2 + cfg.attitude_process_std_radps**2 * dt
        q[BP : BR + 1] = cfg.gyro_bias_std_radps**2 * (1.0 - self._decay**2)
        q[CONTRAST] = (cfg.contrast_rate_std * cfg.ir_nominal_contrast) ** 2 * dt
        self.ekf.Q = np.diag(q)
        self._F = np.eye(7)
        self._F[BP, BP] = self._F[BQ, BQ] = self._F[BR, BR] = self._decay
        self.ekf.F = self._F
        self._r_ir = np.eye(3) * cfg.ir_noise_std_counts**2
        self._r_acc = np.eye(3) * cfg.accel_gravity_std_mps2**2
        self._h_ir = np.zeros((3, 7))
        self._h_acc = np.zeros((3, 7))
        self._h_yaw = np.zeros((1, 7))
        self._h_yaw[0, YAW] = 1.0
        self.rates = np.zeros(3)  # last bias-corrected gyro
        self.contrast_initialised = False
        self.yaw_initialised = False
        self.reset(0.0, 0.0, 0.0, None)

    # ---- life cycle ----------------------------------------------------------------------------
    def reset(self, roll: float, pitch: float, yaw: float | None, contrast: float | None) -> None:
        """Start at (roll, pitch, yaw); yaw None = unknown (first GPS course sets it)."""
        cfg = self.cfg
        x = np.zeros(7)
        x[ROLL], x[PITCH] = roll, pitch
        x[YAW] = yaw if yaw is not None else 0.0
        x[CONTRAST] = contrast if contrast is not None else cfg.ir_nominal_contrast
        p = np.zeros(7)
        p[ROLL] = p[PITCH] = math.radians(10.0) ** 2
        p[YAW] = (cfg.initial_yaw_std_rad if yaw is None else math.radians(5.0)) ** 2
        p[BP : BR + 1] = cfg.gyro_bias_std_radps**2
        p[CONTRAST] = (0.5 * cfg.ir_nominal_contrast) ** 2
        self.ekf.x = x
        self.ekf.P = np.diag(p)
        self.contrast_initialised = contrast is not None
        self.yaw_initialised = yaw is not None

    # ---- prediction ----------------------------------------------------------------------------
    def _propagate(self, gyro: np.ndarray) -> None:
        """x <- f(x, gyro) and the Jacobian into self._F (called by filterpy's predict)."""
        _, _, jac = euler_predict(self.ekf.x, gyro, self.dt, self._decay, self.rates)
        self._F.put(_JAC_FLAT, jac)

    def predict(self, gyro: np.ndarray) -> None:
        self.ekf.predict(gyro)

    # ---- updates -------------------------------------------------------------------------------
    def update_ir(self, ir: np.ndarray) -> None:
        """Thermopile update with (3,) counts [roll, pitch, top]."""
        if not self.contrast_initialised:
            # first sample: C from the three channels (exact at level attitude)
            self.ekf.x[CONTRAST] = max(1.0, float(math.sqrt(ir[0] ** 2 + ir[1] ** 2 + ir[2] ** 2)))
            self.contrast_initialised = True
        self.ekf.update(ir, self._ir_jacobian, self._ir_h, R=self._r_ir)

    def _ir_h(self, x: np.ndarray) -> np.ndarray:
        c = x[CONTRAST]
        sphi, cphi = math.sin(x[ROLL]), math.cos(x[ROLL])
        sth, cth = math.sin(x[PITCH]), math.cos(x[PITCH])
        return np.array([c * sphi, c * sth, c * cphi * cth])

    def _ir_jacobian(self, x: np.ndarray) -> np.ndarray:
        c = x[CONTRAST]
        sphi, cphi = math.sin(x[ROLL]), math.cos(x[ROLL])
        sth, cth = math.sin(x[PITCH]), math.cos(x[PITCH])
        h = self._h_ir
        h[0, ROLL] = c * cphi
        h[0, CONTRAST] = sphi
        h[1, PITCH] = c * cth
        h[1, CONTRAST] = sth
        h[2, ROLL] = -c * sphi * cth
        h[2, PITCH] = -c * cphi * sth
        h[2, CONTRAST] = cphi * cth
        return h

    def update_gravity(self, accel: np.ndarray, velocity_body: np.ndarray) -> bool:
        """Gravity-direction update from the accelerometers; returns whether it was applied."""
        cfg = self.cfg
        w = self.rates
        if w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > cfg.accel_gravity_max_rate_radps**2:
            return False
        # remove the centripetal part w x v of the specific force
        p, q, r = w.tolist()
        u, v, ww = velocity_body.tolist()
        z = accel - np.array([q * ww - r * v, r * u - p * ww, p * v - q * u])
        norm = math.sqrt(float(z @ z))
        if abs(norm - G0) > cfg.accel_gravity_gate_mps2:
            return False
        self.ekf.update(z, self._acc_jacobian, self._acc_h, R=self._r_acc)
        return True

    def _acc_h(self, x: np.ndarray) -> np.ndarray:
        sphi, cphi = math.sin(x[ROLL]), math.cos(x[ROLL])
        sth, cth = math.sin(x[PITCH]), math.cos(x[PITCH])
        return np.array([G0 * sth, -G0 * sphi * cth, -G0 * cphi * cth])

    def _acc_jacobian(self, x: np.ndarray) -> np.ndarray:
        sphi, cphi = math.sin(x[ROLL]), math.cos(x[ROLL])
        sth, cth = math.sin(x[PITCH]), math.cos(x[PITCH])
        h = self._h_acc
        h[0, PITCH] = G0 * cth
        h[1, ROLL] = -G0 * cphi * cth
        h[1, PITCH] = G0 * sphi * sth
        h[2, ROLL] = G0 * sphi * cth
        h[2, PITCH] = G0 * cphi * sth
        return h

    def update_course(self, course: float, std: float, yaw_then: float) -> bool:
        """Yaw update from a GPS course valid when the yaw estimate was `yaw_then`; returns whether used."""
        used = course_update(self.ekf, self._h_yaw, course, std, yaw_then, self.yaw_initialised)
        self.yaw_initialised = self.yaw_initialised or used
        return used
