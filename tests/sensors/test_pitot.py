"""The pitot airspeed sensor (issue 14): off by default, noise in pressure, seeded on its own stream."""

from __future__ import annotations

import numpy as np
import pytest

from ssa_sim.sensors import SensorsConfig, SensorSuite
from ssa_sim.sensors.pitot import Pitot, PitotConfig
from ssa_sim.sensors.suite import declarations
from ssa_sim.state import VehicleState


def test_off_by_default_and_declared_only_when_on():
    suite = SensorSuite(SensorsConfig(), 0, 120.0)
    assert suite.pitot is None and suite.step(0, VehicleState(airspeed_mps=12.0)).airspeed is None
    assert "pitot" not in {d.name for d in declarations(SensorsConfig())}
    on = SensorsConfig(pitot={"enabled": True})
    assert "pitot" in {d.name for d in declarations(on)}


def test_samples_at_its_rate_around_the_true_airspeed():
    suite = SensorSuite(SensorsConfig(pitot={"enabled": True}), 0, 120.0)
    s = VehicleState(airspeed_mps=12.0)
    v = [suite.step(k, s).airspeed for k in range(1200)]
    got = np.array([x for x in v if x is not None])
    assert len(got) == 400  # 40 Hz of 120 Hz
    assert got.mean() == pytest.approx(12.0, abs=0.3) and 0.03 < got.std() < 0.3


def test_noise_is_larger_at_low_speed_and_never_negative():
    p = Pitot(PitotConfig(offset_std_pa=0.0), 3)
    slow = np.array([p.sample(3.0) for _ in range(2000)])
    fast = np.array([p.sample(15.0) for _ in range(2000)])
    assert slow.std() > 2 * fast.std()
    assert (np.array([p.sample(0.0) for _ in range(200)]) >= 0.0).all()


def test_other_sensor_streams_do_not_move_when_the_pitot_is_on():
    s = VehicleState(airspeed_mps=12.0)
    a = SensorSuite(SensorsConfig(), 4, 120.0)
    b = SensorSuite(SensorsConfig(pitot={"enabled": True}), 4, 120.0)
    for k in range(240):
        ma, mb = a.step(k, s), b.step(k, s)
        assert np.array_equal(ma.gyro, mb.gyro) and np.array_equal(ma.accel, mb.accel)
        assert (ma.gps is None) == (mb.gps is None)
