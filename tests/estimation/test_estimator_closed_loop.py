"""The scripted pattern flown by the real vehicle models, closed loop on the estimate."""

from __future__ import annotations

import pytest

from ssa_sim.estimation.bench import fly_pattern
from ssa_sim.vehicles import make_vehicle
from ssa_sim.vehicles.params import FixedWingParams, HelicopterParams

PARAMS = {"fixed_wing": FixedWingParams, "helicopter": HelicopterParams}


def _factory(kind, seed):
    # the parameter models' defaults, so the test does not depend on the shipped files' tuning
    return make_vehicle(kind, params=PARAMS[kind](), seed=seed)


@pytest.mark.parametrize("kind", ["fixed_wing", "helicopter"])
def test_scripted_pattern_attitude_rms_within_2_deg(kind):
    r = fly_pattern(kind, seed=0, vehicle_factory=_factory)
    assert r.duration_s > 100.0
    assert r.roll_rms_deg <= 2.0 and r.pitch_rms_deg <= 2.0, r
    assert r.yaw_rms_deg <= 10.0, r
    # height: the GPS vertical bias (2 m std) dominates; the estimate must stay within a few sigma
    assert r.height_err_rms_m < 6.0, r
    assert r.horiz_err_rms_m < 4.0, r


def test_closed_loop_is_deterministic():
    a = fly_pattern("helicopter", seed=5, vehicle_factory=_factory, max_s=35.0)
    b = fly_pattern("helicopter", seed=5, vehicle_factory=_factory, max_s=35.0)
    c = fly_pattern("helicopter", seed=6, vehicle_factory=_factory, max_s=35.0)
    assert a.duration_s == pytest.approx(35.0)
    assert (a.attitude_rms_deg, a.height_err_mean_m) == (b.attitude_rms_deg, b.height_err_mean_m)
    assert a.attitude_rms_deg != c.attitude_rms_deg
