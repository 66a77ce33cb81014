"""Error injection on the estimate (issue 14): each key corrupts the output as documented, a zero
injection changes nothing and draws nothing, and the noise is seeded apart from the sensors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ssa_sim.estimation import Estimator
from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.inject import InjectConfig
from ssa_sim.sensors import SensorsConfig, SensorSuite
from ssa_sim.state import VehicleState

HZ = 120.0


def _run(inject: dict | None, seed: int = 0, seconds: float = 4.0, sensors: SensorsConfig | None = None):
    """Estimates of a state pitching up at 0.1 rad/s (so that a lag shows), level flight at 12 m/s."""
    cfg = EstimatorConfig(inject=InjectConfig(**(inject or {})))
    suite = SensorSuite(sensors or SensorsConfig(), seed, HZ)
    est = Estimator(cfg, HZ, seed)
    truth, out = [], []
    s = VehicleState(position_enu_m=np.array([0.0, 0.0, 50.0]), velocity_enu_mps=np.array([0.0, 12.0, 0.0]))
    est.reset(s)
    for k in range(int(seconds * HZ)):
        s = s.copy()
        s.time_s = k / HZ
        s.pitch_rad = 0.1 * s.time_s
        s.body_rates_radps = np.array([0.0, 0.1, 0.0])
        s.position_enu_m = np.array([0.0, 12.0 * s.time_s, 50.0])
        e = est.step(suite.step(k, s))
        truth.append((s.roll_rad, s.pitch_rad, s.height_m))
        out.append((e.roll_rad, e.pitch_rad, e.height_m))
    return np.array(truth), np.array(out)


def test_zero_injection_builds_nothing_and_changes_nothing():
    assert not InjectConfig().active
    assert Estimator(EstimatorConfig(), HZ, 0).injector is None
    _, a = _run(None)
    _, b = _run({"attitude_bias_deg": 0.0, "height_noise_m": 0.0}, seed=0)
    assert np.array_equal(a, b)


def test_bias_adds_to_roll_pitch_and_height():
    _, clean = _run(None)
    _, biased = _run({"attitude_bias_deg": 3.0, "height_bias_m": -2.0})
    d = biased - clean
    assert np.allclose(d[:, 0], math.radians(3.0)) and np.allclose(d[:, 1], math.radians(3.0))
    assert np.allclose(d[:, 2], -2.0)


def test_noise_has_its_std_and_its_own_stream():
    _, clean = _run(None)
    _, noisy = _run({"attitude_noise_deg": 2.0, "height_noise_m": 1.5}, seconds=20.0)
    _, clean20 = _run(None, seconds=20.0)
    d = noisy - clean20
    assert np.degrees(d[:, :2].std(axis=0)) == pytest.approx([2.0, 2.0], rel=0.1)
    assert d[:, 2].std() == pytest.approx(1.5, rel=0.1)
    # the sensors' streams are untouched: the estimate under the noise is the clean one
    assert np.array_equal(clean, clean20[: len(clean)])
    _, again = _run({"attitude_noise_deg": 2.0, "height_noise_m": 1.5}, seconds=20.0)
    _, other = _run({"attitude_noise_deg": 2.0, "height_noise_m": 1.5}, seed=1, seconds=20.0)
    assert np.array_equal(noisy, again) and not np.array_equal(
        noisy[:, 0] - clean20[:, 0], other[:, 0] - clean20[:, 0]
    )


def test_lag_delays_the_attitude_by_whole_ticks():
    _, clean = _run(None)
    _, lagged = _run({"attitude_lag_s": 0.25})
    n = int(0.25 * HZ)
    assert np.array_equal(lagged[n:, :2], clean[:-n, :2])
    assert np.array_equal(lagged[:n, :2], np.repeat(clean[:1, :2], n, axis=0))  # held at the first estimate
    assert np.array_equal(lagged[:, 2], clean[:, 2])  # the height is not delayed


def test_ir_contrast_loss_grows_the_estimators_own_error():
    def err(loss):
        sens = SensorsConfig(ir={"contrast_loss": loss})
        t, e = _run(None, seconds=30.0, sensors=sens)
        return float(np.sqrt(np.mean((e[:, :2] - t[:, :2]) ** 2)))

    assert err(0.9) > err(0.0)
