"""The avoidance-policy contract, run over every registered policy on every vehicle it fits: a short
closed loop with the real stack (rendered open field, ground-truth sky), deterministic, and the hooks'
outputs of the declared types."""

import math
from pathlib import Path

import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.policies.base import AvoidancePolicy, FrameOutcome
from ssa_sim.policies.config import SsaConfig
from ssa_sim.policies.registry import registered_policies
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import experiment_from_dict
from ssa_sim.vehicles.registry import VEHICLES, make_vehicle

pytestmark = pytest.mark.slow
OPEN_FIELD = Path(__file__).resolve().parents[2] / "worlds" / "open_field.yaml"
PAIRS = [(p, k) for p, cls in sorted(registered_policies().items()) for k in sorted(VEHICLES)
         if cls.fits(make_vehicle(k), SsaConfig()) is None]  # fmt: skip


def cfg_for(policy, kind, **extra):
    return experiment_from_dict({
        "name": "contract", "world": str(OPEN_FIELD), "vehicle": kind, "segmenter": "ground_truth",
        "condition": "no_state", "duration_s": 6.0, "cruise_speed_mps": 12.0, "ssa": {"policy": policy},
        "output": {"plots": False},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 30}, {"x_m": 0, "y_m": 500}]}, **extra,
    }, "contract.yaml")  # fmt: skip


def test_every_vehicle_has_a_fitting_policy():
    assert {k for _, k in PAIRS} == set(VEHICLES)


@pytest.mark.parametrize(("policy", "kind"), PAIRS)
def test_contract(policy, kind):
    sim = Simulation(cfg_for(policy, kind))
    sim.reset()
    assert isinstance(sim.policy, AvoidancePolicy) and sim.policy.name == policy
    while not sim.loop.done:
        sim.step()
        out = sim.loop.outcome
        assert isinstance(out, FrameOutcome) and isinstance(out.climbing, bool)
        assert getattr(out, "adc", None) is None or all(isinstance(c, int) for c in out.adc)
        row = sim.policy.telemetry(out, sim.loop.detection)
        assert len(row) == len(sim.policy.telemetry_columns)
    res = sim.result()
    assert res.stop_reason == "time_limit" and res.camera_frames == 6 * 30
    assert all(isinstance(k, str) for k in res.policy_summary)
    again = Simulation(cfg_for(policy, kind)).run()
    assert again.recorder.trajectory_csv() == res.recorder.trajectory_csv()
    assert again.recorder.events_csv() == res.recorder.events_csv()
    assert math.isfinite(sim.policy.height_ref_m(sim.loop.cmd))


def test_unknown_policy_names_the_field():
    with pytest.raises(ConfigError) as e:
        cfg_for("zigzag", "helicopter")
    assert (
        e.value.field == "ssa.policy" and "contract.yaml" in e.value.one_line() and "ascend" in str(e.value)
    )


def test_a_policy_that_does_not_fit_the_vehicle_is_refused():
    """The rotorcraft rule slows to 0.2 m/s: a fixed wing cannot."""
    with pytest.raises(ConfigError) as e:
        Simulation(cfg_for("ascend", "fixed_wing")).reset()
    assert e.value.field == "ssa.policy" and "cannot fly the fixed_wing" in str(e.value)
