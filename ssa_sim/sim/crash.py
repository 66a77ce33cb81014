"""What a crash does, one rule per run chosen by the experiment (`crash.stop_on_crash`).

`handle(sim, state, time_s)` runs after the crash event is recorded: it returns the state the run goes on
from, or None to end the run (stop reason "crash").
"""

from __future__ import annotations

import numpy as np

from ssa_sim.state import VehicleState


class CrashRule:
    def handle(self, sim, state: VehicleState, time_s: float) -> VehicleState | None:
        raise NotImplementedError


class StopOnCrash(CrashRule):
    def handle(self, sim, state: VehicleState, time_s: float) -> VehicleState | None:  # noqa: ARG002
        return None


class Respawn(CrashRule):
    """Put the vehicle `respawn_margin_m` above the highest obstacle within `respawn_clear_radius_m` (at
    least its body radius), make the height stick, and restart the sensors and the estimator there."""

    def __init__(self, margin_m: float, clear_radius_m: float):
        self.margin_m, self.clear_radius_m = float(margin_m), float(clear_radius_m)

    def handle(self, sim, state: VehicleState, time_s: float) -> VehicleState | None:
        x, y = float(state.position_enu_m[0]), float(state.position_enu_m[1])
        clear_r = max(sim.radius_m, self.clear_radius_m)
        top = float(sim.world.top_height_m(x, y, clear_r))
        z = max(top, 0.0) + self.margin_m + sim.radius_m
        sim.vehicle.teleport(np.array([x, y, z]))
        new = sim.vehicle.state
        sim.emit(time_s, "respawn", new.position_enu_m, f"{z:.1f}")
        sim.policy.on_respawn(z)
        sim.mission.raise_height_to(z)
        sim.sensors.relocate(new)  # the GPS's latency buffer must not report the pre-crash place
        sim.estimator.reset(new, keep_calibration=True)  # same airframe: keep learnt biases
        return new


def crash_rule(cfg) -> CrashRule:
    """The experiment's crash block as a rule."""
    c = cfg.crash
    return StopOnCrash() if c.stop_on_crash else Respawn(c.respawn_margin_m, c.respawn_clear_radius_m)
