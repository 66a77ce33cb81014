"""Coupled GPS/INS EKF (filterpy ExtendedKalmanFilter, as LeanEKF): attitude, IR calibration, position, velocity.

State x (15,):
    0-2   roll, pitch, yaw (rad)                     3-5   gyro bias p, q, r (rad/s)
    6     IR contrast C (counts)                     7-8   IR roll / pitch neutral offset (rad)
    9-11  position ENU (m)                           12-14 velocity ENU (m/s)

Prediction, every tick: Euler-angle kinematics on the bias-corrected gyros; velocity from the
accelerometers rotated by the attitude, plus gravity; position from velocity. The velocity block of
the Jacobian depends on the attitude (d(R f)/d(euler)), so a tilt error makes the velocity drift and the
GPS velocity sees it: the accelerometers, through GPS, tell the filter the direction of gravity in
every flight condition (straight, turning or accelerating), and that calibrates the IR neutral offsets
that the thermopiles alone cannot see. This is the usual loosely coupled INS/GPS scheme.

Updates:
- IR (each sample): Paparazzi's thermopile model h = [C sin(roll + o_r), C sin(pitch + o_p),
  C cos(roll + o_r) cos(pitch + o_p)]; the top pair makes C observable.
- GPS (each fix, `latency` ticks old): position and velocity against the buffered state of the fix's
  time, z_shifted = z + x_now - x_then, correction applied now (no re-propagation).
- GPS course (each fix above `course_min_speed_mps`): yaw = atan2(v_east, v_north), Mahalanobis-gated
  (flying backwards is not a yaw fix). No magnetometer, as in the paper: heading from the GPS track.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.kinematics import ATTITUDE_JAC_ENTRIES, course_update, euler_predict
from ssa_sim.estimation.lean_ekf import LeanEKF
from ssa_sim.frames import G0, rot_ned_from_body

ROLL, PITCH, YAW, BP, BQ, BR, CONTRAST, OFF_R, OFF_P = range(9)
POS, VEL = 9, 12
NX = 15

# flat indices (into the 15x15 F) of the time-varying Jacobian entries, in the order _propagate writes
_JAC_ENTRIES = ATTITUDE_JAC_ENTRIES + [(VEL + row, col) for col in (ROLL, PITCH, YAW) for row in (0, 1, 2)]
_JAC_FLAT = np.array([r * 15 + c for r, c in _JAC_ENTRIES])


class _InsEKF(LeanEKF):
    """filterpy's EKF with a nonlinear propagation (its default predict_x is F x + B u)."""

    def __init__(self, owner: InsFilter):
        super().__init__(dim_x=NX, dim_z=3)
        self._owner = owner

    def predict_x(self, u=0):
        self._owner._propagate(*u)


class InsFilter:
    def __init__(self, cfg: EstimatorConfig, physics_hz: float, latency_ticks: int):
        self.cfg = cfg
        self.dt = dt = 1.0 / float(physics_hz)
        self.latency_ticks = latency_ticks
        self.ekf = _InsEKF(self)
        self._decay = math.exp(-dt / cfg.gyro_bias_tau_s)
        q = np.zeros(NX)
        q[ROLL : YAW + 1] = (cfg.gyro_noise_std_radps * dt) ** 2 + cfg.attitude_process_std_radps**2 * dt
        q[BP : BR + 1] = cfg.gyro_bias_std_radps**2 * (1.0 - self._decay**2)
        q[CONTRAST] = (cfg.contrast_rate_std * cfg.ir_nominal_contrast) ** 2 * dt
        q[OFF_R : OFF_P + 1] = cfg.ir_offset_rate_std_rad**2 * dt
        q[POS : POS + 3] = 1e-8
        q[VEL : VEL + 3] = (cfg.accel_noise_std_mps2 * dt) ** 2 + cfg.ins_accel_psd_mps2**2 * dt
        self.ekf.Q = np.diag(q)
        F = np.eye(NX)
        F[BP, BP] = F[BQ, BQ] = F[BR, BR] = self._decay
        F[POS : POS + 3, VEL : VEL + 3] = np.eye(3) * dt
        self._F = F
        self.ekf.F = F
        self._r_ir = np.eye(3) * cfg.ir_noise_std_counts**2
        self._r_gps = np.diag(
            [cfg.gps_position_std_horizontal_m**2] * 2
            + [cfg.gps_position_std_vertical_m**2]
            + [cfg.gps_velocity_std_horizontal_mps**2] * 2
            + [cfg.gps_velocity_std_vertical_mps**2]
        )
        self._h_ir = np.zeros((3, NX))
        self._h_gps = np.zeros((6, NX))
        self._h_gps[:, POS : POS + 6] = np.eye(6)
        self._h_yaw = np.zeros((1, NX))
        self._h_yaw[0, YAW] = 1.0
        # ring buffer of [position, velocity, yaw] of the last latency_ticks + 1 ticks
        self._hist = np.zeros((latency_ticks + 1, 7))
        self._tick = 0
        self._z6 = np.zeros(6)
        self.rates = np.zeros(3)
        self.reset(0.0, 0.0, None, None, None)

    # ---- life cycle ----------------------------------------------------------------------------
    def reset(
        self,
        roll: float,
        pitch: float,
        yaw: float | None,
        position: np.ndarray | None,
        velocity: np.ndarray | None,
        keep_calibration: bool = False,
    ) -> None:
        """Start at the given attitude/position/velocity (None = unknown). keep_calibration keeps the
        learnt gyro biases, IR contrast and IR offsets with their covariance (e.g. a respawn)."""
        cfg = self.cfg
        old_x, old_p = self.ekf.x.copy(), self.ekf.P.copy()
        keep = keep_calibration and getattr(self, "contrast_initialised", False)
        x = np.zeros(NX)
        x[ROLL], x[PITCH] = roll, pitch
        x[YAW] = yaw if yaw is not None else 0.0
        x[CONTRAST] = cfg.ir_nominal_contrast
        p = np.zeros(NX)
        p[ROLL] = p[PITCH] = math.radians(10.0) ** 2
        p[YAW] = (cfg.initial_yaw_std_rad if yaw is None else math.radians(5.0)) ** 2
        p[BP : BR + 1] = cfg.gyro_bias_std_radps**2
        p[CONTRAST] = (0.5 * cfg.ir_nominal_contrast) ** 2
        p[OFF_R : OFF_P + 1] = cfg.ir_offset_std_rad**2
        p[POS : POS + 3] = 1.0 if position is not None else 1e4
        p[VEL : VEL + 3] = 0.25 if velocity is not None else 1e4
        if position is not None:
            x[POS : POS + 3] = position
        if velocity is not None:
            x[VEL : VEL + 3] = velocity
        P = np.diag(p)
        if keep:
            cal = slice(BP, OFF_P + 1)
            x[cal] = old_x[cal]
            P[cal, cal] = old_p[cal, cal]
        self.ekf.x = x
        self.ekf.P = P
        self.contrast_initialised = keep
        self.yaw_initialised = yaw is not None
        self.nav_initialised = position is not None
        self._tick = 0
        self._hist[:, :6] = x[POS : POS + 6]
        self._hist[:, 6] = x[YAW]

    # ---- prediction ----------------------------------------------------------------------------
    def _propagate(self, gyro: np.ndarray, accel: np.ndarray) -> None:
        """x <- f(x, gyro, accel); the Jacobian goes into self._F (filterpy then propagates P)."""
        x = self.ekf.x
        dt = self.dt
        (phi, theta, psi), sth, jac = euler_predict(x, gyro, dt, self._decay, self.rates)
        spsi, cpsi = math.sin(psi), math.cos(psi)
        # specific force in NED; d(R f)/d(euler) = [m_roll x a, m_pitch x a, m_yaw x a] with m the
        # NED directions of the three Euler rotation axes
        an, ae, ad = (rot_ned_from_body(phi, theta, psi) @ accel).tolist()
        ct = math.cos(theta)
        m = ((cpsi * ct, spsi * ct, -sth), (-spsi, cpsi, 0.0), (0.0, 0.0, 1.0))
        for mx, my, mz in m:
            # NED (m x a) -> ENU rows: east, north, up
            jac.append(dt * (mz * an - mx * ad))
            jac.append(dt * (my * ad - mz * ae))
            jac.append(-dt * (mx * ae - my * an))
        # one vectorised write of the time-varying Jacobian entries (see _JAC_FLAT)
        self._F.put(_JAC_FLAT, jac)
        a_e, a_n, a_u = ae, an, -ad - G0
        vx, vy, vz = x[VEL : VEL + 3].tolist()
        x[POS : POS + 6] = (
            x[POS] + dt * (vx + 0.5 * dt * a_e),
            x[POS + 1] + dt * (vy + 0.5 * dt * a_n),
            x[POS + 2] + dt * (vz + 0.5 * dt * a_u),
            vx + dt * a_e,
            vy + dt * a_n,
            vz + dt * a_u,
        )

    def predict(self, gyro: np.ndarray, accel: np.ndarray) -> None:
        self.ekf.predict((gyro, accel))
        self._tick += 1
        row = self._hist[self._tick % self._hist.shape[0]]
        x = self.ekf.x
        row[:6] = x[POS : POS + 6]
        row[6] = x[YAW]

    def _ago(self, ticks: int) -> np.ndarray:
        return self._hist[(self._tick - ticks) % self._hist.shape[0]]

    # ---- IR --------------------------------------------------------------------------------------
    def update_ir(self, ir: np.ndarray) -> None:
        """Thermopile update with (3,) counts [roll, pitch, top]."""
        if not self.contrast_initialised:
            # first sample: C from the three channels (exact at level attitude)
            self.ekf.x[CONTRAST] = max(1.0, float(math.sqrt(float(ir @ ir))))
            self.contrast_initialised = True
        self.ekf.update(ir, self._ir_jacobian, self._ir_h, R=self._r_ir)

    def _ir_h(self, x: np.ndarray) -> np.ndarray:
        c = x[CONTRAST]
        a, b = x[ROLL] + x[OFF_R], x[PITCH] + x[OFF_P]
        return np.array([c * math.sin(a), c * math.sin(b), c * math.cos(a) * math.cos(b)])

    def _ir_jacobian(self, x: np.ndarray) -> np.ndarray:
        c = x[CONTRAST]
        a, b = x[ROLL] + x[OFF_R], x[PITCH] + x[OFF_P]
        sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
        h = self._h_ir
        h[0, ROLL] = h[0, OFF_R] = c * ca
        h[0, CONTRAST] = sa
        h[1, PITCH] = h[1, OFF_P] = c * cb
        h[1, CONTRAST] = sb
        h[2, ROLL] = h[2, OFF_R] = -c * sa * cb
        h[2, PITCH] = h[2, OFF_P] = -c * ca * sb
        h[2, CONTRAST] = ca * cb
        return h

    # ---- GPS -------------------------------------------------------------------------------------
    def update_gps(self, position: np.ndarray, velocity: np.ndarray) -> None:
        """A fix valid `latency_ticks` ago."""
        ekf = self.ekf
        z = self._z6
        z[:3] = position
        z[3:] = velocity
        if not self.nav_initialised:
            # first fix: start there, moved forward by the latency at the fix velocity
            ekf.x[POS : POS + 6] = z
            ekf.x[POS : POS + 3] += velocity * self.latency_ticks * self.dt
            ekf.P[POS : POS + 6, :] = 0.0
            ekf.P[:, POS : POS + 6] = 0.0
            ekf.P[POS : POS + 6, POS : POS + 6] = self._r_gps
            self._hist[:, :6] = ekf.x[POS : POS + 6]
            self.nav_initialised = True
            return
        then = self._ago(self.latency_ticks)
        zs = z + (ekf.x[POS : POS + 6] - then[:6])
        ekf.update(zs, lambda _x: self._h_gps, lambda _x: _x[POS : POS + 6], R=self._r_gps)
        self._hist[self._tick % self._hist.shape[0], :6] = ekf.x[POS : POS + 6]

    def update_course(self, course: float, std: float) -> bool:
        """Yaw update from the course of a fix valid `latency_ticks` ago; returns whether it was used."""
        yaw_then = self._ago(self.latency_ticks)[6] if self.latency_ticks > 0 else self.ekf.x[YAW]
        was_initialised = self.yaw_initialised
        used = course_update(self.ekf, self._h_yaw, course, std, yaw_then, was_initialised)
        if used:
            self.yaw_initialised = True
            if was_initialised:  # an update (not the first setting): the history holds the corrected yaw
                self._hist[self._tick % self._hist.shape[0], 6] = self.ekf.x[YAW]
        return used
