"""LeanEKF (ssa_sim.estimation.lean_ekf) gives filterpy's estimates bit for bit.

The golden digests were computed at df51923, where both attitude filters used filterpy's own
ExtendedKalmanFilter.predict / update: sha256 over every tick's EstimatedState (float64 bytes of
time, roll, pitch, yaw, then position, velocity, body rates and the three std vectors), sensors
seeded 1, estimator started at the true initial state, 120 Hz, the first 30 s of each scenario.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter

from ssa_sim.estimation import Estimator, EstimatorConfig
from ssa_sim.estimation.lean_ekf import LeanEKF
from ssa_sim.estimation.synthetic import scenario
from ssa_sim.sensors import SensorsConfig, SensorSuite

HZ = 120
GOLDEN_SECONDS = 30.0  # the first 30 s of each scenario (the full lengths were compared once too)
GOLDEN = {
    ("ins", "level"): "516a3802f3bc05d6767e04569ddb3764688ba5d5c39dcb6193aff9c08d030383",
    ("ins", "banked_turn"): "0c50d18f6c1a75b5082d0453966458302befcde9e041cc19540c249e3c3e98b3",
    ("ins", "acceleration"): "2a68dbe2f8b7b480f48f7857748c8318d68082a1aaab2e0c099e933d665060ca",
    ("ins", "pattern"): "255fc2e5d6c3fa26a9cc0dc58bba085e4a3535699fb6d1b20cd84f455a86b73b",
    ("decoupled", "level"): "995cdbe9fdc3626eacf7236477bb5537a971252560a4e1267a6287636feee414",
    ("decoupled", "banked_turn"): "119a99b2bd1f79bfd52d3755ed89c196ecfd3973071a3e11f0c3e669eb12258c",
    ("decoupled", "acceleration"): "ec1bc438f0f0e23670de186cf4d365fa3cb2f633ff795de04969f890f2509fb7",
    ("decoupled", "pattern"): "14aabdf236003118f59f26406d3544e03107294a8d7b815b52985c8aa0dcd5e6",
}


def estimates_digest(kind: str, name: str, seconds: float | None = None) -> str:
    traj = scenario(name, HZ)
    if seconds is not None:
        traj = traj[: int(seconds * HZ)]
    suite = SensorSuite(SensorsConfig(), 1, HZ)
    est = Estimator(EstimatorConfig(filter=kind), HZ)
    est.reset(traj[0])
    h = hashlib.sha256()
    for k, s in enumerate(traj):
        o = est.step(suite.step(k, s))
        h.update(np.array([o.time_s, o.roll_rad, o.pitch_rad, o.yaw_rad], np.float64).tobytes())
        for a in (
            o.position_enu_m,
            o.velocity_enu_mps,
            o.body_rates_radps,
            o.attitude_std_rad,
            o.position_std_m,
            o.velocity_std_mps,
        ):
            h.update(np.ascontiguousarray(a, np.float64).tobytes())
    return h.hexdigest()


@pytest.mark.parametrize(("kind", "name"), sorted(GOLDEN))
def test_estimates_unchanged_since_filterpy(kind: str, name: str):
    assert estimates_digest(kind, name, GOLDEN_SECONDS) == GOLDEN[(kind, name)]


@pytest.mark.parametrize("kind", ["ins", "decoupled"])
def test_lean_equals_filterpy_in_the_same_process(monkeypatch, kind: str):
    # 20 s of the pattern (turns, climbs, GPS and IR updates, course updates) with either method set
    lean = estimates_digest(kind, "pattern", 20.0)
    monkeypatch.setattr(LeanEKF, "predict", ExtendedKalmanFilter.predict)
    monkeypatch.setattr(LeanEKF, "update", ExtendedKalmanFilter.update)
    assert estimates_digest(kind, "pattern", 20.0) == lean


def _pair():
    rng = np.random.default_rng(5)
    a = rng.normal(size=(4, 4))
    out = []
    for cls in (LeanEKF, ExtendedKalmanFilter):
        f = cls(dim_x=4, dim_z=2)
        f.x = np.arange(4.0)
        f.P = a @ a.T + np.eye(4)
        f.F = np.eye(4) + 0.01 * a
        f.Q = np.eye(4) * 0.01
        out.append(f)
    return out


def test_update_and_predict_match_filterpy_with_scalar_r_and_residual():
    lean, ref = _pair()
    h = np.array([[1.0, 0, 0.5, 0], [0, 1.0, 0, -0.2]])
    for f in (lean, ref):
        f.predict()
        f.update(
            np.array([0.3, 1.2]),
            lambda x: h,
            lambda x: h @ x,
            R=0.04,
            residual=lambda z, hz: np.array(
                [np.arctan2(np.sin(z[0] - hz[0]), np.cos(z[0] - hz[0])), z[1] - hz[1]]
            ),
        )
        f.update(None, lambda x: h, lambda x: h @ x)  # no measurement: nothing changes
    for attr in ("x", "P", "S", "SI", "K", "y"):
        assert np.array_equal(getattr(lean, attr), getattr(ref, attr)), attr


def test_non_finite_innovation_covariance_raises_like_filterpy():
    h = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    for f in _pair():
        f.P[0, 0] = np.nan
        with pytest.raises(ValueError, match="infs or NaNs"):
            f.update(np.zeros(2), lambda x: h, lambda x: h @ x, R=np.eye(2))
