"""Fixtures of the vehicle tests: one JSBSim fixed wing per module (its trim costs ~0.1 s)."""

from __future__ import annotations

import pytest

from ssa_sim.vehicles import make_vehicle


@pytest.fixture(scope="module")
def fw():
    return make_vehicle("fixed_wing")


@pytest.fixture()
def heli():
    return make_vehicle("helicopter")
