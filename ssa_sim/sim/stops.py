"""Stop rules: small objects the loop asks at fixed points of a physics tick whether the run ends.

phase "before_command": after the mission update (MissionComplete); "after_tick": after the estimator
(HeightLimit, TimeLimit). What a crash does is the crash rule's (ssa_sim.sim.crash). `check(sim)` returns the stop reason or None and may record the event that says why.
"""

from __future__ import annotations


class StopRule:
    phase = "after_tick"

    def check(self, sim) -> str | None:
        raise NotImplementedError


class MissionComplete(StopRule):
    phase = "before_command"

    def check(self, sim) -> str | None:
        return "completed" if sim.mission.completed else None


class HeightLimit(StopRule):
    """A runaway climb ends the run (logged)."""

    def __init__(self, max_height_m: float):
        self.max_height_m = float(max_height_m)

    def check(self, sim) -> str | None:
        s = sim.loop.state
        if s.height_m > self.max_height_m:
            sim.emit(sim.tick_end_s, "height_limit", s.position_enu_m, f"{s.height_m:.1f}")
            return "height_limit"
        return None


class TimeLimit(StopRule):
    def __init__(self, n_ticks: int):
        self.n_ticks = int(n_ticks)

    def check(self, sim) -> str | None:
        if sim.loop.tick >= self.n_ticks:
            sim.emit(sim.time_s, "time_limit", sim.loop.state.position_enu_m, "")
            return "time_limit"
        return None


def default_stop_rules(cfg, n_ticks: int) -> list[StopRule]:
    """The experiment's stop block as rules, in the order they are asked."""
    rules: list[StopRule] = []
    if cfg.stop.on_complete:
        rules.append(MissionComplete())
    rules += [HeightLimit(cfg.stop.max_height_m), TimeLimit(n_ticks)]
    return rules
