"""Shared fixtures: one JSBSim fixed wing per test module (its trim costs ~0.1 s)."""

from __future__ import annotations

import numpy as np
import pytest

from ssa_sim.vehicles import make_vehicle
from ssa_sim.vehicles.state import NavCommand

DT = 1.0 / 120.0


@pytest.fixture(scope="module")
def fw():
    return make_vehicle("fixed_wing")


@pytest.fixture()
def heli():
    return make_vehicle("helicopter")


def fly(vehicle, cmd: NavCommand, seconds: float, state=None, nav_fn=None):
    """Step `vehicle` for `seconds` with the true state as nav; returns the list of states."""
    state = vehicle.state if state is None else state
    out = []
    for _ in range(int(round(seconds / DT))):
        state = vehicle.step(cmd, state if nav_fn is None else nav_fn(state), DT)
        out.append(state)
    return out


def arr(states, attr):
    return np.array([getattr(s, attr) for s in states])
