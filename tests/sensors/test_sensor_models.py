"""Sensor models: noise statistics, rates, latency, IR formula, rate validation, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.sensors import (
    SKY_CONTRAST,
    GpsConfig,
    GyroConfig,
    InfraredConfig,
    SensorsConfig,
    SensorSuite,
    ir_counts,
)
from ssa_sim.state import VehicleState

HZ = 120


def _moving_state(k: int) -> VehicleState:
    t = k / HZ
    return VehicleState(
        time_s=t,
        position_enu_m=np.array([10.0 * t, 0.0, 30.0]),
        velocity_enu_mps=np.array([10.0, 0.0, 0.0]),
        roll_rad=0.1,
        pitch_rad=-0.05,
        body_rates_radps=np.array([0.01, 0.02, -0.03]),
    )


def _run(cfg: SensorsConfig, seed: int, n: int):
    suite = SensorSuite(cfg, seed, HZ)
    return suite, [suite.step(k, _moving_state(k)) for k in range(n)]


def test_imu_white_noise_std_matches_config():
    # no bias: the error is the white noise alone
    cfg = SensorsConfig(gyro=GyroConfig(noise_std_radps=0.02, bias_std_radps=0.0))
    _, meas = _run(cfg, 3, 20000)
    err = np.array([m.gyro for m in meas]) - np.array([0.01, 0.02, -0.03])
    np.testing.assert_allclose(err.std(axis=0), 0.02, rtol=0.05)
    np.testing.assert_allclose(err.mean(axis=0), 0.0, atol=0.02 * 0.05)
    acc_err = np.array([m.accel for m in meas]) - VehicleState().specific_force_body_mps2
    # accel white 0.2 plus a slow bias of 0.05 -> the spread is dominated by 0.2
    assert np.all(np.abs(acc_err.std(axis=0) - 0.2) < 0.03)


def test_gyro_bias_is_gauss_markov_with_configured_std_and_tau():
    cfg = SensorsConfig(gyro=GyroConfig(noise_std_radps=0.0, bias_std_radps=0.01, bias_tau_s=2.0))
    # many short independent runs would be slow; one long run gives ~600 correlation times
    suite, meas = _run(cfg, 5, HZ * 1200)
    b = np.array([m.gyro for m in meas])[:, 0] - 0.01
    assert abs(b.std() - 0.01) < 0.0015
    lag = int(2.0 * HZ)
    rho = np.corrcoef(b[:-lag], b[lag:])[0, 1]
    assert abs(rho - math.exp(-1.0)) < 0.1


def test_noise_scale_multiplies_noise():
    base = SensorsConfig(gyro=GyroConfig(noise_std_radps=0.02, bias_std_radps=0.0))
    scaled = base.model_copy(update={"noise_scale": 3.0})
    _, m1 = _run(base, 1, 6000)
    _, m3 = _run(scaled, 1, 6000)
    s1 = np.std([m.gyro[0] for m in m1])
    s3 = np.std([m.gyro[0] for m in m3])
    assert s3 / s1 == pytest.approx(3.0, rel=1e-6)  # same stream, scaled


def test_gps_rate_and_latency():
    suite, meas = _run(SensorsConfig(), 2, HZ * 10)
    ticks = [m.tick for m in meas if m.gps is not None]
    assert np.all(np.diff(ticks) == HZ // 4)  # 4 Hz
    assert ticks[0] >= 24
    assert all(m.ir is not None for m in meas[::2]) and all(m.ir is None for m in meas[1::2])  # 60 Hz
    # latency: the fix reports the state of 0.2 s earlier (x = 10 t)
    for m in meas:
        if m.gps is not None:
            assert m.gps.valid_time_s == pytest.approx(m.time_s - 0.2)
    # with the position noise removed the offset is bias only (small vs the 2 m that 0.2 s makes)
    cfg = SensorsConfig(gps=GpsConfig(position_std_horizontal_m=0.0, bias_std_horizontal_m=0.0))
    _, meas = _run(cfg, 2, HZ * 10)
    for m in meas:
        if m.gps is not None:
            assert m.gps.position_enu_m[0] == pytest.approx(10.0 * (m.time_s - 0.2), abs=1e-9)


def test_gps_noise_statistics():
    cfg = SensorsConfig(gps=GpsConfig(bias_std_horizontal_m=0.0, bias_std_vertical_m=0.0))
    _, meas = _run(cfg, 4, HZ * 1500)
    fixes = [m for m in meas if m.gps is not None]
    pos_err = np.array(
        [f.gps.position_enu_m - np.array([10.0 * f.gps.valid_time_s, 0.0, 30.0]) for f in fixes]
    )
    vel_err = np.array([f.gps.velocity_enu_mps - np.array([10.0, 0.0, 0.0]) for f in fixes])
    np.testing.assert_allclose(pos_err.std(axis=0), [2.0, 2.0, 4.0], rtol=0.06)
    np.testing.assert_allclose(vel_err.std(axis=0), 0.5, rtol=0.06)


def test_ir_formula_at_known_attitudes():
    for roll, pitch in [(0.0, 0.0), (0.3, 0.0), (0.0, -0.2), (-0.4, 0.25)]:
        r, p, t = ir_counts(roll, pitch, 150.0)
        assert r == pytest.approx(math.sin(roll) * 150.0)
        assert p == pytest.approx(math.sin(pitch) * 150.0)
        assert t == pytest.approx(math.cos(roll) * math.cos(pitch) * 150.0)
    # noise-free sensor with no offsets reproduces the formula through the suite
    ir = InfraredConfig(
        noise_std_counts=0.0, neutral_std_rad=0.0, offset_std_counts=0.0, sky_preset="overcast"
    )
    suite = SensorSuite(SensorsConfig(ir=ir), 0, HZ)
    c = suite.ir.nominal_contrast
    assert c == SKY_CONTRAST["overcast"][0]
    m = suite.step(0, _moving_state(0))
    np.testing.assert_allclose(m.ir, ir_counts(0.1, -0.05, suite.ir.contrast), rtol=1e-12)
    assert abs(suite.ir.contrast - c) < 0.5 * c


def test_ir_noise_std_and_contrast_varies_with_preset():
    ir = InfraredConfig(neutral_std_rad=0.0, offset_std_counts=0.0, sky_preset="clear")
    _, meas = _run(SensorsConfig(ir=ir), 6, HZ * 100)
    samples = np.array([m.ir for m in meas if m.ir is not None])
    # roll channel: sin(0.1) * C with C varying by ~3 %, plus 2 counts white noise
    resid = samples[:, 0] - math.sin(0.1) * 150.0
    assert 1.8 < np.diff(resid).std() / math.sqrt(2) < 2.2
    means = {}
    for preset in SKY_CONTRAST:
        s = SensorSuite(SensorsConfig(ir=InfraredConfig(sky_preset=preset)), 1, HZ)
        tops = [s.step(k, _moving_state(k)).ir for k in range(2400)]
        means[preset] = np.mean([t[2] for t in tops if t is not None])
    assert means["clear"] > means["scattered"] > means["low_sun"] > means["overcast"]


@pytest.mark.parametrize(
    "cfg, field",
    [
        (SensorsConfig(ir=InfraredConfig(rate_hz=50.0)), "ir.rate_hz"),
        (SensorsConfig(gps=GpsConfig(rate_hz=7.0)), "gps.rate_hz"),
        (SensorsConfig(gps=GpsConfig(latency_s=0.205)), "gps.latency_s"),
    ],
)
def test_rate_validation_names_the_field(cfg, field):
    with pytest.raises(ConfigError) as exc:
        SensorSuite(cfg, 0, HZ)
    assert field in str(exc.value)
    assert "120" in str(exc.value)


def test_same_seed_same_stream_different_seed_different():
    def stream(seed):
        _, meas = _run(SensorsConfig(), seed, HZ * 5)
        parts = []
        for m in meas:
            parts.append(m.gyro)
            parts.append(m.accel)
            if m.ir is not None:
                parts.append(m.ir)
            if m.gps is not None:
                parts.extend([m.gps.position_enu_m, m.gps.velocity_enu_mps])
        return np.concatenate(parts)

    a, b, c = stream(7), stream(7), stream(8)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_ticks_must_be_consecutive():
    suite = SensorSuite(SensorsConfig(), 0, HZ)
    suite.step(0, VehicleState())
    with pytest.raises(ValueError):
        suite.step(2, VehicleState())


def test_relocate_clears_the_gps_latency_buffer():
    """After a move (respawn), the next fixes report the new place, not the buffered pre-move positions."""
    cfg = SensorsConfig(
        gps=GpsConfig(
            position_std_horizontal_m=0.0,
            position_std_vertical_m=0.0,
            bias_std_horizontal_m=0.0,
            bias_std_vertical_m=0.0,
        )
    )

    def first_fix_after_move(relocate: bool):
        suite = SensorSuite(cfg, 0, HZ)
        for k in range(HZ * 2):
            suite.step(k, _moving_state(k))
        moved = _moving_state(HZ * 2)
        moved.position_enu_m = moved.position_enu_m + np.array([0.0, 0.0, 50.0])
        if relocate:
            suite.relocate(moved)
        k = HZ * 2
        while True:
            m = suite.step(k, moved)
            if m.gps is not None:
                return m.gps.position_enu_m
            k += 1

    assert first_fix_after_move(relocate=True)[2] == pytest.approx(80.0)
    assert first_fix_after_move(relocate=False)[2] == pytest.approx(30.0)  # the stale buffered height
