"""Contract over every declared sensor: its declaration is checked once, and it samples at that rate."""

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.sensors import SensorsConfig, SensorSuite
from ssa_sim.sensors.suite import declarations
from ssa_sim.state import VehicleState

NAMES = [d.name for d in declarations(SensorsConfig())]


@pytest.mark.parametrize("name", NAMES)
def test_declared_rate_latency_and_noise(name):
    cfg = SensorsConfig()
    suite = SensorSuite(cfg, seed=0, physics_hz=120.0)
    decl = suite.decls[name]
    assert all(v >= 0 for v in decl.noise.values()) and decl.noise
    state = VehicleState(velocity_enu_mps=np.array([0.0, 10.0, 0.0]))
    samples = [getattr(suite.step(k, state), name) for k in range(240)]
    got = [k for k, v in enumerate(samples) if v is not None]
    every = 1 if decl.rate_hz is None else round(120.0 / decl.rate_hz)
    delay = round(decl.latency_s * 120.0)
    assert got == [k for k in range(240) if k % every == 0 and k >= delay]


@pytest.mark.parametrize("name", [d.name for d in declarations(SensorsConfig()) if d.rate_hz is not None])
def test_a_rate_that_does_not_divide_names_the_field(name):
    cfg = SensorsConfig.model_validate({name: {"rate_hz": 7.0}})
    with pytest.raises(ConfigError) as e:
        SensorSuite(cfg, seed=0, physics_hz=120.0, source="exp.yaml")
    assert e.value.field == f"{name}.rate_hz" and "exp.yaml" in e.value.one_line()


def test_noise_scale_scales_every_declared_noise():
    base = {d.name: d.noise for d in declarations(SensorsConfig())}
    half = {d.name: d.noise for d in declarations(SensorsConfig(noise_scale=0.5))}
    for name, noise in base.items():
        assert half[name] == pytest.approx({k: 0.5 * v for k, v in noise.items()})
