"""Missions: waypoint lists with forced heights (the stars of the paper's Figure 9).

A mission is a list of horizontal waypoints. A waypoint with `height_m` set is a "star": when the
vehicle reaches it, the height reference is forced back to that height (10 m in the paper's missions,
250 m in the control runs). Between stars the height reference is whatever the SSA policy made it
(climbs only raise it). With `settle: true` (a hovering vehicle) the vehicle stays at a star until its height
is within `settle_tolerance_m` of the forced height (or `settle_timeout_s` has passed: the SSA may hold it
higher) before leaving for the next waypoint, as in
section 4.2.1 ("after reaching this waypoint, the MAV is ordered to move to a height of 10 m again.
Subsequently, it leaves for another waypoint"); a vehicle that cannot hover sets the height and flies
on (`settle: false`).

A waypoint's `leg_height_m` is the height ordered for the leg towards it, applied when it becomes the
target (the park experiment of section 5.1: "ordered to descend to 0 m" towards the trees).

The mission is complete when its last waypoint is reached (and settled, when settling).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field, model_validator

from ssa_sim.config import DATA_ROOT, StrictModel, load_yaml, parse_model
from ssa_sim.errors import ConfigError

MISSIONS_DIR = DATA_ROOT / "experiments" / "missions"


# Physical ranges (docs/exit_status.md): a waypoint within 100 km of the origin, heights from the
# ground to 5 km above it (far above any small UAV's ceiling, so only typos are refused).
MAX_COORD_M = 100_000.0
MAX_HEIGHT_M = 5_000.0
Coord = Annotated[float, Field(ge=-MAX_COORD_M, le=MAX_COORD_M)]
Height = Annotated[float, Field(ge=0.0, le=MAX_HEIGHT_M)]


class Waypoint(StrictModel):
    """One waypoint: ENU x (east) and y (north) in metres; `height_m` set makes it a star."""

    x_m: Coord
    y_m: Coord
    height_m: Height | None = None
    # Height ordered for the leg TO this waypoint, applied when it becomes the target (it may be lower
    # than the current height: section 5.1's "ordered to descend to 0 m" towards the trees).
    leg_height_m: Height | None = None
    label: str = Field("", max_length=200)


class MissionConfig(StrictModel):
    """A mission, inline or read from experiments/missions/<preset>.yaml.

    all_heights_m: when set, every waypoint becomes a star at that height and leg heights are dropped
    (the 250 m control runs, the park's 190 m control).
    """

    preset: str | None = None
    description: str = Field("", max_length=10_000)
    waypoints: list[Waypoint] = Field(default_factory=list, max_length=10_000)
    reach_radius_m: float = Field(10.0, gt=0.0, le=1000.0)
    settle: bool = True
    settle_tolerance_m: float = Field(1.0, gt=0.0, le=100.0)
    # The SSA may keep the vehicle above the forced height (obstacles in view while descending): after
    # this long at a star the mission goes on anyway ("settled" with detail "timeout").
    settle_timeout_s: float = Field(150.0, gt=0.0, le=86_400.0)  # a descent from 110 m at 1.5 m/s takes 70 s
    all_heights_m: Height | None = None
    # The first waypoint is where the vehicle starts; the first leg flies to waypoints[1].
    start_at_first: bool = True

    @model_validator(mode="after")
    def _enough_waypoints(self) -> MissionConfig:
        if len(self.waypoints) < 2:
            raise ValueError("a mission needs at least two waypoints")
        return self

    def resolved_waypoints(self) -> list[Waypoint]:
        if self.all_heights_m is None:
            return list(self.waypoints)
        # Control runs: every waypoint a star at that height, and no leg orders anything lower.
        return [
            w.model_copy(update={"height_m": self.all_heights_m, "leg_height_m": None})
            for w in self.waypoints
        ]

    def start_height_m(self) -> float:
        """Height at the start: the first star's forced height (10 m, or 250 m in control runs)."""
        for w in self.resolved_waypoints():
            if w.height_m is not None:
                return float(w.height_m)
        return 10.0


def preset_path(name: str) -> Path:
    return MISSIONS_DIR / f"{name}.yaml"


def resolve_mission_data(data: object, source: str | Path) -> dict:
    """Turn the `mission:` entry of an experiment (a preset name, or a mapping with optional `preset`)
    into a full mapping with the preset's waypoints filled in; keys given inline win over the preset's."""
    if isinstance(data, str):
        data = {"preset": data}
    if not isinstance(data, dict):
        raise ConfigError(source, "mission", "expected a preset name or a mapping")
    name = data.get("preset")
    if name is None:
        return dict(data)
    # A plain file stem: no path parts, no NUL, not longer than a file name may be (the OS would raise).
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.\-]{1,80}", name) or name.startswith("."):
        raise ConfigError(source, "mission.preset", f"invalid preset name {name!r}"[:200])
    path = preset_path(name)
    if not path.is_file():
        known = sorted(p.stem for p in MISSIONS_DIR.glob("*.yaml"))
        raise ConfigError(source, "mission.preset", f"unknown mission {name!r} (known: {', '.join(known)})")
    preset = load_yaml(path)
    if not isinstance(preset, dict):
        raise ConfigError(path, None, "expected a mapping")
    # Validate the preset on its own so that its errors name its file.
    parse_model(MissionConfig, {**preset, "preset": name}, path)
    merged = {**preset, **data}
    if "waypoints" not in data:
        merged["waypoints"] = preset.get("waypoints", [])
    return merged


@dataclass
class MissionEvent:
    kind: str  # "waypoint" | "settled" | "completed"
    index: int
    label: str


class Mission:
    """Runtime state of a mission: the current target waypoint and the height reference.

    `update(position)` is called every physics tick with the (estimated) position; it returns the
    events of that tick. The height reference `height_ref_m` is forced by stars and raised by the SSA
    policies through `raise_height_to()` / `set_height_ref()`.
    """

    def __init__(self, cfg: MissionConfig):
        self.cfg = cfg
        self.waypoints = cfg.resolved_waypoints()
        self.xy = np.array([[w.x_m, w.y_m] for w in self.waypoints], dtype=float)
        self.height_ref_m = cfg.start_height_m()
        self.target_index = 1 if cfg.start_at_first else 0
        self.reached = 0
        self.completed = False
        self._settling = False
        self._settle_start_s = 0.0
        if cfg.start_at_first:
            self.reached = 1  # the start waypoint counts as reached
        self._apply_leg_height()

    @property
    def n_waypoints(self) -> int:
        return len(self.waypoints)

    @property
    def target(self) -> Waypoint:
        return self.waypoints[min(self.target_index, self.n_waypoints - 1)]

    @property
    def settling(self) -> bool:
        return self._settling

    def target_enu(self) -> np.ndarray:
        """(3,) target: the current waypoint's x, y and the height reference."""
        w = self.target
        return np.array([w.x_m, w.y_m, self.height_ref_m])

    def start_position(self) -> np.ndarray:
        w = self.waypoints[0]
        return np.array([w.x_m, w.y_m, self.cfg.start_height_m()])

    def start_heading(self) -> float:
        """Heading (from north, clockwise) from the start waypoint to the first target."""
        d = self.xy[self.target_index] - self.xy[0]
        return math.atan2(d[0], d[1])

    def set_height_ref(self, height_m: float) -> None:
        self.height_ref_m = float(height_m)

    def raise_height_to(self, height_m: float) -> None:
        """SSA climbs only ever raise the height reference."""
        self.height_ref_m = max(self.height_ref_m, float(height_m))

    def update(self, position_enu: np.ndarray, time_s: float = 0.0) -> list[MissionEvent]:
        """Advance the mission for the vehicle at `position_enu` (3,) at `time_s`; return what happened."""
        if self.completed:
            return []
        events: list[MissionEvent] = []
        i = self.target_index
        w = self.waypoints[i]
        if self._settling:
            reached = abs(float(position_enu[2]) - self.height_ref_m) <= self.cfg.settle_tolerance_m
            timeout = time_s - self._settle_start_s >= self.cfg.settle_timeout_s
            if reached or timeout:
                self._settling = False
                events.append(
                    MissionEvent("settled", i, w.label if reached else f"{w.label} timeout".strip())
                )
                self._advance(events)
            return events
        dx = float(position_enu[0]) - w.x_m
        dy = float(position_enu[1]) - w.y_m
        if dx * dx + dy * dy <= self.cfg.reach_radius_m**2:
            self.reached += 1
            events.append(MissionEvent("waypoint", i, w.label))
            if w.height_m is not None:
                self.height_ref_m = float(w.height_m)
                if (
                    self.cfg.settle
                    and abs(float(position_enu[2]) - self.height_ref_m) > self.cfg.settle_tolerance_m
                ):
                    self._settling = True
                    self._settle_start_s = float(time_s)
                    return events
            self._advance(events)
        return events

    def _advance(self, events: list[MissionEvent]) -> None:
        if self.target_index >= self.n_waypoints - 1:
            self.completed = True
            events.append(MissionEvent("completed", self.target_index, self.waypoints[-1].label))
        else:
            self.target_index += 1
            self._apply_leg_height()

    def _apply_leg_height(self) -> None:
        leg = self.waypoints[self.target_index].leg_height_m
        if leg is not None:
            self.height_ref_m = float(leg)
