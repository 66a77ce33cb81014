"""Navigation KF (filterpy KalmanFilter): position and velocity from accelerometers and delayed GPS.

State x (6,): [position ENU (m), velocity ENU (m/s)]. The accelerometers, rotated to ENU with the
attitude estimate and with gravity added back, are the control input every tick. GPS fixes arrive
`latency` ticks late: the filter keeps a ring buffer of its own past states and compares a fix with the
state of the time the fix was valid (z_shifted = z + x_now - x_then), then applies the correction to
the current state. That is the usual "delayed measurement against a buffered state" approximation: it
is exact in the mean for a linear system with no correction in between, and needs no re-propagation.
"""

from __future__ import annotations

import numpy as np
from filterpy.kalman import KalmanFilter

from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.frames import G0

_GRAVITY_ENU = np.array([0.0, 0.0, -G0])


class NavigationFilter:
    def __init__(self, cfg: EstimatorConfig, physics_hz: float, latency_ticks: int):
        self.cfg = cfg
        dt = 1.0 / float(physics_hz)
        self.dt = dt
        kf = KalmanFilter(dim_x=6, dim_z=6, dim_u=3)
        kf.F = np.eye(6)
        kf.F[0:3, 3:6] = np.eye(3) * dt
        kf.B = np.vstack([np.eye(3) * 0.5 * dt * dt, np.eye(3) * dt])
        kf.H = np.eye(6)
        qv = cfg.accel_psd_mps2**2 * dt
        # velocity random walk, and the position it integrates (white-acceleration model)
        kf.Q = np.zeros((6, 6))
        for i in range(3):
            kf.Q[i, i] = qv * dt * dt / 3.0
            kf.Q[i, i + 3] = kf.Q[i + 3, i] = qv * dt / 2.0
            kf.Q[i + 3, i + 3] = qv
        kf.R = np.diag(
            [cfg.gps_position_std_horizontal_m**2] * 2
            + [cfg.gps_position_std_vertical_m**2]
            + [cfg.gps_velocity_std_horizontal_mps**2] * 2
            + [cfg.gps_velocity_std_vertical_mps**2]
        )
        self.kf = kf
        self.latency_ticks = latency_ticks
        self._hist = np.zeros((latency_ticks + 1, 6))
        self._tick = 0
        self._z = np.zeros(6)
        self.initialised = False
        self.reset(None, None)

    def reset(self, position: np.ndarray | None, velocity: np.ndarray | None) -> None:
        x = np.zeros(6)
        p = np.full(6, 100.0**2)
        if position is not None:
            x[:3] = position
            p[:3] = 1.0
        if velocity is not None:
            x[3:] = velocity
            p[3:] = 0.5**2
        self.kf.x = x
        self.kf.P = np.diag(p)
        self.initialised = position is not None
        self._hist[:] = x
        self._tick = 0

    def predict(self, accel_enu_specific: np.ndarray) -> None:
        """Propagate with the ENU specific force (m/s^2); gravity is added here."""
        self.kf.predict(accel_enu_specific + _GRAVITY_ENU)
        self._tick += 1
        self._hist[self._tick % self._hist.shape[0]] = self.kf.x

    def state_ago(self, ticks: int) -> np.ndarray:
        """The filter state of `ticks` (<= latency) ticks ago (a view)."""
        return self._hist[(self._tick - ticks) % self._hist.shape[0]]

    def update_gps(self, position: np.ndarray, velocity: np.ndarray) -> None:
        """A fix valid `latency_ticks` ago."""
        z = self._z
        z[:3] = position
        z[3:] = velocity
        if not self.initialised:
            # first fix: start there, moved forward by the latency at the fix velocity
            self.kf.x = z.copy()
            self.kf.x[:3] += velocity * self.latency_ticks * self.dt
            self.kf.P = self.kf.R.copy()
            self._hist[:] = self.kf.x
            self.initialised = True
            return
        then = self.state_ago(self.latency_ticks)
        self.kf.update(z + (self.kf.x - then))
        # keep the buffer consistent with the corrected present
        self._hist[self._tick % self._hist.shape[0]] = self.kf.x
