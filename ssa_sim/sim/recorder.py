"""What a run records: the trajectory (the core's columns and the policy's, sampled at the log rate)
and the events.

Kept as plain Python lists during the run (cheap appends at 10 Hz) and turned into numpy arrays
for the summary and the plots. CSV text is formatted with a fixed format so that identical runs give
byte-identical files.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

# The core's trajectory columns, before and after the policy's own (its telemetry_columns). Units in the
# names; NaN where a value does not apply.
CORE_HEAD: tuple[str, ...] = (
    "time_s",
    "x_m", "y_m", "z_m",
    "vx_mps", "vy_mps", "vz_mps",
    "roll_rad", "pitch_rad", "yaw_rad",
    "est_x_m", "est_y_m", "est_z_m",
    "est_roll_rad", "est_pitch_rad", "est_yaw_rad",
    "cmd_x_m", "cmd_y_m", "cmd_z_m",
    "cmd_speed_mps", "cmd_climb_rate_mps",
    "height_ref_m", "waypoint_index",
    "s_all", "s_b_max", "uncertainty",
)  # fmt: skip
CORE_TAIL: tuple[str, ...] = ("obstacle_top_m",)


def trajectory_columns(policy_columns: Sequence[str] = ()) -> tuple[str, ...]:
    """The columns of trajectory.csv with a policy's own in the middle."""
    return (*CORE_HEAD, *policy_columns, *CORE_TAIL)


EVENT_COLUMNS: tuple[str, ...] = ("time_s", "kind", "x_m", "y_m", "z_m", "detail")
# The events the loop itself records (the mission's, the crash rule's, the stop rules'); a policy
# declares its own (AvoidancePolicy.event_kinds).
CORE_EVENTS: tuple[str, ...] = (
    "waypoint", "settled", "completed", "crash", "respawn", "height_limit", "time_limit",
)  # fmt: skip


def _fmt(v: float) -> str:
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return f"{float(v):.6f}"


@dataclass
class Recorder:
    columns: tuple[str, ...] = field(default_factory=trajectory_columns)
    rows: list[tuple] = field(default_factory=list)
    events: list[tuple] = field(default_factory=list)

    def add_row(self, row: tuple) -> None:
        self.rows.append(row)

    def event(self, time_s: float, kind: str, position: np.ndarray | None, detail: str = "") -> None:
        p = (math.nan, math.nan, math.nan) if position is None else tuple(float(v) for v in position[:3])
        self.events.append((float(time_s), kind, *p, detail))

    def count(self, kind: str) -> int:
        return sum(1 for e in self.events if e[1] == kind)

    def events_of(self, kind: str) -> list[tuple]:
        return [e for e in self.events if e[1] == kind]

    def trajectory(self) -> dict[str, np.ndarray]:
        """Column name -> (N,) float array."""
        if not self.rows:
            return {c: np.zeros(0) for c in self.columns}
        arr = np.array(self.rows, dtype=float)
        return {c: arr[:, i] for i, c in enumerate(self.columns)}

    def trajectory_csv(self) -> str:
        out = io.StringIO()
        out.write(",".join(self.columns) + "\n")
        for row in self.rows:
            out.write(",".join(_fmt(v) for v in row) + "\n")
        return out.getvalue()

    def events_csv(self) -> str:
        out = io.StringIO()
        out.write(",".join(EVENT_COLUMNS) + "\n")
        for e in self.events:
            detail = str(e[5]).replace(",", ";").replace("\n", " ")
            out.write(",".join([_fmt(e[0]), e[1], _fmt(e[2]), _fmt(e[3]), _fmt(e[4]), detail]) + "\n")
        return out.getvalue()
