"""`bench estimator` in wind (issue 14 acceptance): the fixed wing, flying its pitot in 5 m/s of wind
with light turbulence, keeps its attitude estimate within 2 deg RMS."""

from __future__ import annotations

from ssa_sim.estimation.bench import fly_pattern
from ssa_sim.world.wind import WindConfig


def test_fixed_wing_attitude_rms_in_5_mps_light_turbulence():
    r = fly_pattern("fixed_wing", 0, wind=WindConfig(speed_mps=5.0, from_deg=270.0, turbulence="light"))
    assert r.duration_s == 160.0
    assert r.attitude_rms_deg <= 2.0
    assert abs(r.height_err_mean_m) < 3.0
