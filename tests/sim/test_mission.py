"""Mission logic: reaching waypoints, forced heights (stars), settling, completion, control heights."""

import numpy as np
import pytest
from pydantic import ValidationError

from ssa_sim.sim.mission import Mission, MissionConfig


def cfg(**kw):
    wps = kw.pop(
        "waypoints",
        [
            {"x_m": 0, "y_m": 0, "height_m": 10, "label": "A"},
            {"x_m": 100, "y_m": 0, "label": "mid"},
            {"x_m": 100, "y_m": 100, "height_m": 10, "label": "B"},
        ],
    )
    return MissionConfig(waypoints=wps, **kw)


def test_start_and_heading():
    m = Mission(cfg())
    np.testing.assert_allclose(m.start_position(), [0, 0, 10])
    assert m.start_heading() == pytest.approx(np.pi / 2)  # east
    assert m.target_index == 1 and m.reached == 1
    np.testing.assert_allclose(m.target_enu(), [100, 0, 10])


def test_waypoint_reached_only_within_radius():
    m = Mission(cfg(reach_radius_m=5))
    assert m.update(np.array([94.0, 0, 30])) == []
    ev = m.update(np.array([96.0, 1.0, 30]))
    assert [e.kind for e in ev] == ["waypoint"] and ev[0].label == "mid"
    assert m.target_index == 2 and m.reached == 2


def test_climbs_raise_and_stars_force_height_with_settling():
    m = Mission(cfg(settle=True, settle_tolerance_m=1.0))
    m.raise_height_to(35.0)
    m.raise_height_to(20.0)  # climbs never lower it
    assert m.height_ref_m == 35.0
    m.update(np.array([100.0, 0, 35]))
    assert m.height_ref_m == 35.0  # non-star waypoint keeps the climbed height
    ev = m.update(np.array([100.0, 100.0, 35]))
    assert [e.kind for e in ev] == ["waypoint"] and m.height_ref_m == 10.0
    assert m.settling and not m.completed
    assert m.update(np.array([100.0, 100.0, 20])) == []
    ev = m.update(np.array([100.0, 100.0, 10.5]))
    assert [e.kind for e in ev] == ["settled", "completed"] and m.completed
    assert m.update(np.array([0.0, 0, 10])) == []


def test_no_settling_fixed_wing_moves_on_at_once():
    m = Mission(cfg(settle=False))
    m.update(np.array([100.0, 0, 30]))
    ev = m.update(np.array([100.0, 100, 30]))
    assert [e.kind for e in ev] == ["waypoint", "completed"] and m.height_ref_m == 10.0


def test_control_all_heights():
    m = Mission(cfg(all_heights_m=250.0))
    assert m.start_position()[2] == 250.0
    assert all(w.height_m == 250.0 for w in m.waypoints)
    m.update(np.array([100.0, 0, 250.2]))
    assert m.height_ref_m == 250.0 and m.target_index == 2


def test_needs_two_waypoints():
    with pytest.raises(ValidationError):
        MissionConfig(waypoints=[{"x_m": 0, "y_m": 0}])


def test_leg_height_applies_when_targeted():
    m = Mission(
        cfg(
            waypoints=[
                {"x_m": 0, "y_m": 0, "height_m": 30},
                {"x_m": 300, "y_m": 0, "leg_height_m": 0.0},
                {"x_m": 0, "y_m": 0, "height_m": 30},
                {"x_m": 300, "y_m": 0, "leg_height_m": 0.0},
            ],
            settle=False,
        )
    )
    assert m.start_position()[2] == 30 and m.height_ref_m == 0.0  # descend at once towards the trees
    m.raise_height_to(12.0)
    m.update(np.array([300.0, 0, 12]))
    assert m.height_ref_m == 12.0  # a leg waypoint is not a star: the raised height stays
    m.update(np.array([0.0, 0, 12]))
    assert m.height_ref_m == 0.0  # star 30 m then the next leg orders 0 m again


def test_settle_timeout():
    m = Mission(cfg(settle=True, settle_timeout_s=30.0))
    m.update(np.array([100.0, 0, 40]), 10.0)
    m.update(np.array([100.0, 100, 40]), 20.0)
    assert m.settling
    assert m.update(np.array([100.0, 100, 25]), 49.0) == []  # the SSA holds it at 25 m
    ev = m.update(np.array([100.0, 100, 25]), 50.0)
    assert [e.kind for e in ev] == ["settled", "completed"] and ev[0].label == "B timeout"
