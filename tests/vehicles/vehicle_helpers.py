"""Flight helpers for the vehicle tests (a uniquely named module: `conftest` is not importable by name
when several test folders have one)."""

from __future__ import annotations

import numpy as np

from ssa_sim.state import NavCommand

DT = 1.0 / 120.0


def fly(vehicle, cmd: NavCommand, seconds: float, state=None, nav_fn=None):
    """Step `vehicle` for `seconds` with the true state (or nav_fn(state)) as nav; returns the states."""
    state = vehicle.state if state is None else state
    out = []
    for _ in range(int(round(seconds / DT))):
        state = vehicle.step(cmd, state if nav_fn is None else nav_fn(state), DT)
        out.append(state)
    return out


def arr(states, attr):
    return np.array([getattr(s, attr) for s in states])
