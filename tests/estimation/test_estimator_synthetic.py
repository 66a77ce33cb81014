"""Estimator on synthetic, kinematically consistent trajectories (no vehicle model needed)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ssa_sim.estimation import EstimatedState, Estimator, EstimatorConfig
from ssa_sim.estimation.synthetic import scenario
from ssa_sim.sensors import InfraredConfig, SensorsConfig, SensorSuite

HZ = 120


def _fly(
    name: str,
    seed: int = 1,
    est_cfg: EstimatorConfig | None = None,
    known_start: bool = True,
    sensors: SensorsConfig | None = None,
):
    traj = scenario(name, HZ)
    suite = SensorSuite(sensors or SensorsConfig(), seed, HZ)
    est = Estimator(est_cfg or EstimatorConfig(), HZ)
    est.reset(traj[0] if known_start else None)
    out = [est.step(suite.step(k, s)) for k, s in enumerate(traj)]
    return traj, out


def _att_err_deg(traj, out, skip_s=5.0):
    n = int(skip_s * HZ)
    e = np.array(
        [(o.roll_rad - s.roll_rad, o.pitch_rad - s.pitch_rad) for s, o in zip(traj, out, strict=True)]
    )
    return np.degrees(e[n:])


@pytest.mark.parametrize("filter_kind", ["ins", "decoupled"])
@pytest.mark.parametrize("name", ["level", "banked_turn", "acceleration", "pattern"])
def test_pitch_roll_rms_within_2_deg(name, filter_kind):
    traj, out = _fly(name, est_cfg=EstimatorConfig(filter=filter_kind))
    err = _att_err_deg(traj, out)
    rms = np.sqrt((err**2).mean(axis=0))
    assert np.all(rms <= 2.0), rms
    # the reported uncertainty is of the right order (not wildly over/under-confident)
    std = np.degrees(np.mean([o.attitude_std_rad[:2] for o in out[HZ * 5 :]], axis=0))
    assert np.all(std < 3.0) and np.all(std > 0.05)


def test_converges_from_unknown_start():
    traj, out = _fly("banked_turn", seed=3, known_start=False)
    err = _att_err_deg(traj, out, skip_s=10.0)
    assert np.sqrt((err**2).mean()) <= 2.0
    yaw_err = [
        abs((o.yaw_rad - s.yaw_rad + math.pi) % (2 * math.pi) - math.pi)
        for s, o in zip(traj, out, strict=True)
    ]
    assert np.degrees(np.mean(yaw_err[HZ * 10 :])) < 5.0
    pos_err = np.array([o.position_enu_m - s.position_enu_m for s, o in zip(traj, out, strict=True)])[
        HZ * 10 :
    ]
    assert np.all(np.sqrt((pos_err**2).mean(axis=0)) < [3.0, 3.0, 5.0])


def test_gps_latency_is_compensated():
    # flying north at 12 m/s, 0.2 s of latency is 2.4 m; compensated, the along-track error has no lag
    traj, out = _fly("level", seed=2)
    _, out_nolat = _fly("level", seed=2, est_cfg=EstimatorConfig(gps_latency_s=0.0))
    along = np.array([o.position_enu_m[1] - s.position_enu_m[1] for s, o in zip(traj, out, strict=True)])[
        HZ * 10 :
    ]
    along_nolat = np.array(
        [o.position_enu_m[1] - s.position_enu_m[1] for s, o in zip(traj, out_nolat, strict=True)]
    )[HZ * 10 :]
    # the GPS bias of this seed is common to both; the ignored latency adds about -2.4 m on top
    assert along_nolat.mean() - along.mean() == pytest.approx(-2.4, abs=0.6)


def test_gyro_bias_is_estimated():
    traj, out = _fly("pattern", seed=4)
    suite = SensorSuite(SensorsConfig(), 4, HZ)
    raw = np.array([suite.step(k, s).gyro - s.body_rates_radps for k, s in enumerate(traj)])
    corr = np.array([o.body_rates_radps - s.body_rates_radps for s, o in zip(traj, out, strict=True)])
    # low-pass both (1 s) to compare the bias part rather than the white noise
    k = np.ones(HZ) / HZ
    raw_lp = np.array([np.convolve(raw[:, i], k, "valid") for i in range(2)])
    corr_lp = np.array([np.convolve(corr[:, i], k, "valid") for i in range(2)])
    assert np.sqrt((corr_lp**2).mean()) < 0.7 * np.sqrt((raw_lp**2).mean())


def test_deterministic_and_output_shapes():
    _, a = _fly("level", seed=9)
    _, b = _fly("level", seed=9)
    assert all(
        x.roll_rad == y.roll_rad and np.array_equal(x.position_enu_m, y.position_enu_m)
        for x, y in zip(a, b, strict=True)
    )
    o = a[-1]
    assert isinstance(o, EstimatedState)
    for v in (o.position_enu_m, o.velocity_enu_mps, o.body_rates_radps, o.attitude_std_rad, o.position_std_m):
        assert v.shape == (3,) and np.all(np.isfinite(v))
    # height uncertainty larger than horizontal, as the GPS is
    assert o.position_std_m[2] > o.position_std_m[0]


def test_ins_calibrates_ir_neutral_offsets():
    # badly mounted thermopiles (2 deg std misalignment): the IR alone turns it into attitude error,
    # the GPS/INS coupling sees the tilt through the velocity and learns the offsets
    sensors = SensorsConfig(ir=InfraredConfig(neutral_std_rad=math.radians(2.0), sky_preset="overcast"))
    traj, out_ins = _fly("pattern", seed=1, sensors=sensors)
    _, out_dec = _fly("pattern", seed=1, sensors=sensors, est_cfg=EstimatorConfig(filter="decoupled"))
    late = 60.0  # after a minute of flight
    rms_ins = np.sqrt((_att_err_deg(traj, out_ins, late) ** 2).mean())
    rms_dec = np.sqrt((_att_err_deg(traj, out_dec, late) ** 2).mean())
    assert rms_ins < 1.0
    assert rms_ins < 0.5 * rms_dec


def test_hover_keeps_attitude_and_reports_growing_yaw_uncertainty():
    from ssa_sim.estimation.synthetic import helicopter_trajectory

    traj = helicopter_trajectory(40.0, HZ, [(0, 0.0)], yaw_knots_deg=[(0, 45.0)])
    suite = SensorSuite(SensorsConfig(), 2, HZ)
    est = Estimator(EstimatorConfig(), HZ)
    est.reset(traj[0])
    out = [est.step(suite.step(k, s)) for k, s in enumerate(traj)]
    assert np.sqrt((_att_err_deg(traj, out) ** 2).mean()) <= 1.0
    # no GPS course in hover: the yaw std grows (gyro-only), and says so
    assert out[-1].attitude_std_rad[2] > 2.0 * out[HZ * 2].attitude_std_rad[2]


def test_bad_latency_is_a_config_error():
    from ssa_sim.errors import ConfigError

    with pytest.raises(ConfigError, match="gps_latency_s"):
        Estimator(EstimatorConfig(gps_latency_s=0.205), HZ)


def test_bench_command_rejects_bad_repeats(capsys):
    from ssa_sim.cli import main

    assert main(["bench", "estimator", "--repeats", "0"]) == 2
    assert "--repeats" in capsys.readouterr().err


def test_reset_can_keep_the_learnt_calibration():
    sensors = SensorsConfig(ir=InfraredConfig(neutral_std_rad=math.radians(2.0)))
    traj = scenario("pattern", HZ)
    suite = SensorSuite(sensors, 1, HZ)
    est = Estimator(EstimatorConfig(), HZ)
    est.reset(traj[0])
    half = len(traj) // 2
    for k in range(half):
        est.step(suite.step(k, traj[k]))
    learnt = est.ins.ekf.x[7:9].copy()
    assert np.all(np.abs(learnt) > 0.0)
    est.reset(traj[half], keep_calibration=True)
    np.testing.assert_array_equal(est.ins.ekf.x[7:9], learnt)
    est.reset(traj[half])
    assert np.all(est.ins.ekf.x[7:9] == 0.0)
