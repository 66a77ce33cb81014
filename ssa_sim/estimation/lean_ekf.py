"""filterpy's ExtendedKalmanFilter without its per-call bookkeeping; the arithmetic is unchanged.

filterpy (1.4.5) spends much of a small filter's step on things this project never reads: copies of
the prior and posterior (x_prior, P_prior, x_post, P_post), a deepcopy of z, argument checks, and
scipy's finiteness check inside the inverse of S. `LeanEKF.predict` and `LeanEKF.update` perform
the same numpy / scipy operations in the same order on the same operands, so x and P come out bit
for bit as filterpy's (tests/estimation/test_lean_ekf.py checks it on every synthetic scenario);
S, SI, K and y are kept as filterpy keeps them. A non-finite S still raises filterpy's ValueError.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as linalg
from filterpy.kalman import ExtendedKalmanFilter
from numpy import dot


class LeanEKF(ExtendedKalmanFilter):
    """Drop-in for ExtendedKalmanFilter (override `predict_x` for a nonlinear propagation)."""

    def predict(self, u=0) -> None:
        self.predict_x(u)
        self.P = dot(self.F, self.P).dot(self.F.T) + self.Q

    def update(self, z, HJacobian, Hx, R=None, args=(), hx_args=(), residual=np.subtract) -> None:  # noqa: N803 - filterpy's names
        if z is None:
            return
        if not isinstance(args, tuple):
            args = (args,)
        if not isinstance(hx_args, tuple):
            hx_args = (hx_args,)
        if R is None:
            R = self.R
        elif np.isscalar(R):
            R = np.eye(self.dim_z) * R
        if np.isscalar(z) and self.dim_z == 1:
            z = np.asarray([z], float)
        H = HJacobian(self.x, *args)
        P = self.P
        PHT = dot(P, H.T)
        S = dot(H, PHT) + R
        if not np.isfinite(S).all():
            raise ValueError("array must not contain infs or NaNs")  # scipy's check, as filterpy meets it
        SI = linalg.inv(S, check_finite=False)
        K = PHT.dot(SI)
        y = residual(z, Hx(self.x, *hx_args))
        self.x = self.x + dot(K, y)
        I_KH = self._I - dot(K, H)  # noqa: N806
        self.P = dot(I_KH, P).dot(I_KH.T) + dot(K, R).dot(K.T)
        self.S, self.SI, self.K, self.y = S, SI, K, y
        self._log_likelihood = self._likelihood = self._mahalanobis = None
