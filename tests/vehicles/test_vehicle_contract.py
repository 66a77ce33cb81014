"""The vehicle contract, run over every registered kind (as PyFlyt's drone mappings and Gymnasium's
check_env over every id), plus a kind registered from a test without touching the package."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ssa_sim.policies.registry import policy_class
from ssa_sim.state import NavCommand
from ssa_sim.vehicles.registry import (
    VEHICLES,
    VehicleSpec,
    load_vehicle_params,
    make_vehicle,
    register_vehicle,
)

KINDS = sorted(VEHICLES)


@pytest.mark.parametrize("kind", KINDS)
def test_contract(kind):
    spec = VEHICLES[kind]
    assert spec.kind == kind and spec.default_file.is_file()
    assert isinstance(load_vehicle_params(spec.default_file), spec.params_model)
    v = make_vehicle(kind, seed=0)
    assert v.physics_hz > 0 and v.body_radius_m > 0 and v.climb_rate_max_mps > 0 and v.min_speed_mps >= 0
    speed = max(10.0, v.min_speed_mps + 2.0)
    s0 = v.initial_state(np.array([0.0, 0.0, 50.0]), 0.0, speed)
    assert s0.position_enu_m[2] == 50.0 and s0.yaw_rad == 0.0
    v.reset(s0)
    cmd = NavCommand(np.array([0.0, 500.0, 50.0]), speed, None)
    for _ in range(int(v.physics_hz)):  # one second towards the north, level
        s = v.step(cmd, v.state, 1.0 / v.physics_hz)
    assert s.position_enu_m[1] > 0.5 * speed and abs(s.position_enu_m[2] - 50.0) < 5.0
    assert all(math.isfinite(x) for x in (*s.position_enu_m, s.roll_rad, s.pitch_rad, s.yaw_rad))
    t = v.teleport(np.array([10.0, 20.0, 80.0]))
    assert np.allclose(t.position_enu_m, [10.0, 20.0, 80.0]) and np.allclose(
        v.state.position_enu_m, t.position_enu_m
    )
    assert 0.0 < v.theta_max_rad(0.05) <= math.pi / 2
    # its default avoidance policy is registered and can fly it
    from ssa_sim.policies.config import SsaConfig

    cls = policy_class(None, kind)
    assert cls.name == spec.default_policy and cls.fits(v, SsaConfig()) is None


def test_a_vehicle_registered_from_outside_the_package(tmp_path):
    """A third airframe is one VehicleSpec: the experiment schema then accepts its kind."""
    from typing import Literal

    import yaml

    from ssa_sim.vehicles.helicopter import Helicopter
    from ssa_sim.vehicles.params import HelicopterParams

    class QuadParams(HelicopterParams):
        vehicle: Literal["quad"] = "quad"

    class Quad(Helicopter):
        kind = "quad"

    params = tmp_path / "quad.yaml"
    params.write_text(yaml.safe_dump({"vehicle": "quad", "physics_hz": 240.0}))
    try:
        register_vehicle(VehicleSpec("quad", lambda p, f, seed: Quad(p, seed), QuadParams, params, "ascend"))
        from ssa_sim.sim.experiment import VehicleConfig

        assert VehicleConfig(kind="quad").kind == "quad"
        assert make_vehicle("quad").physics_hz == 240.0
        assert make_vehicle("quad", params={"climb_max_mps": 1.0}).climb_rate_max_mps == 1.0
    finally:
        VEHICLES.pop("quad", None)


def test_helicopter_needs_no_jsbsim():
    """jsbsim is imported only where the fixed wing is built: with it blocked, a helicopter still flies."""
    code = textwrap.dedent("""
        import sys
        class Block:
            def find_spec(self, name, path=None, target=None):
                if name == "jsbsim" or name.startswith("jsbsim."):
                    raise ImportError("jsbsim blocked by the test")
        sys.meta_path.insert(0, Block())
        from ssa_sim.vehicles import make_vehicle
        from ssa_sim.sim.experiment import load_experiment
        v = make_vehicle("helicopter")
        load_experiment("experiments/simple_path.yaml")
        assert "jsbsim" not in sys.modules
        try:
            make_vehicle("fixed_wing")
        except ImportError as e:
            print("fixed wing:", e)
        print("ok", v.kind)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "ok helicopter" in out.stdout and "jsbsim blocked" in out.stdout
