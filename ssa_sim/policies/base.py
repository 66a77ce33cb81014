"""The avoidance-policy interface (`ssa.policy` in an experiment; the registry is policies/registry.py).

The loop (ssa_sim.sim.core) knows no policy kind: on every camera frame it calls `decide(FrameInput)` and
gets a `FrameOutcome`; between frames it asks for the autopilot's `NavCommand`; it tells the policy about
waypoints, respawns and crashes. A policy writes its own events through `ctx.emit` (`decide` adds the
climb / refusal transitions of the outcome). What a policy adds to trajectory.csv it declares in
`telemetry_columns` and returns from `telemetry`; the SSA policies share SSA_TELEMETRY.

Settings: a policy may declare `settings_model` (a ssa_sim.config.StrictModel subclass); the experiment
gives its values under `ssa.settings:`, validated at load (a bad value names the file and
`ssa.settings.<field>`), and the policy reads them as `self.settings`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ssa_sim.config import StrictModel, parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.state import NavCommand

NAN = math.nan


@dataclass
class PolicyContext:
    """What a policy may use: the resolved experiment, the vehicle, the mission, the world, the SSA
    perception and the camera frame interval; `emit(time_s, kind, position, detail)` records an event."""

    cfg: Any  # ExperimentConfig
    vehicle: Any
    mission: Any
    world: Any
    perception: Any
    camera_dt_s: float
    emit: Callable[[float, str, np.ndarray | None, str], None]


@dataclass
class FrameInput:
    """One camera frame as the policy sees it. `state` is the true state (for logs and explanations only:
    a policy decides on `est`); `armed` is False before avoidance_after_s or with avoidance off; `action`
    is an agent's action when the loop is driven from outside (ssa_sim.envs), else None."""

    time_s: float
    state: Any
    est: Any
    detection: Any
    armed: bool
    action: Any = None


@dataclass
class FrameOutcome:
    """climbing: the policy is avoiding (climbing, raising the waypoint); refused: a detection was dropped
    as too uncertain; gated: dropped by the attitude window; theta_r_rad: the relative pitch of the
    highest obstacle pixel (NaN if none). A policy may return a subclass with more (its telemetry)."""

    climbing: bool = False
    refused: bool = False
    gated: bool = False
    theta_r_rad: float = NAN


@dataclass(frozen=True)
class Column:
    """A trajectory.csv column a policy adds: its name (unit in the name, as the core's) and unit."""

    name: str
    unit: str


#: the columns of every shipped policy, between the core's detection and obstacle-top columns
SSA_TELEMETRY: tuple[Column, ...] = (
    Column("theta_r_rad", "rad"),
    Column("climbing", "flag"),
    Column("obstacle_detected", "flag"),
    Column("refused", "flag"),
    Column("adc_s_b", "counts"),
    Column("adc_s_all", "counts"),
)


#: the events every policy's `decide` records: the transitions of its outcome
SSA_EVENTS: tuple[str, ...] = ("climb_start", "climb_stop", "uncertainty_refusal", "attitude_refusal")


@dataclass(frozen=True)
class SignalPlot:
    """A plot of one telemetry column against a threshold over time (the fixed wing's Figure 15)."""

    column: str
    threshold: float
    label: str
    axis_label: str


class AvoidancePolicy:
    """Base class: the hooks the loop calls. Subclasses override what they need."""

    name = "base"
    #: recompute the NavCommand on every physics tick (not only at frames and mission events)
    command_each_tick = False
    #: the plot of a telemetry column against a threshold; None = no plot
    signal_plot: SignalPlot | None = None
    #: the policy's own settings (`ssa.settings:`); None = it takes none
    settings_model: ClassVar[type[StrictModel] | None] = None
    #: what the policy adds to each trajectory row (see `telemetry`)
    telemetry_columns: ClassVar[tuple[Column, ...]] = SSA_TELEMETRY
    #: the event kinds the policy may record (events.csv has a documented schema: docs/outputs.md)
    event_kinds: ClassVar[tuple[str, ...]] = SSA_EVENTS
    _last: FrameOutcome = FrameOutcome()

    def __init__(self, ctx: PolicyContext):
        self.ctx = dataclasses.replace(ctx, emit=self._declared_only(ctx.emit))
        self.settings = self.parse_settings(getattr(ctx.cfg.ssa, "settings", None))
        self._last = FrameOutcome()

    def _declared_only(self, emit: Callable) -> Callable:
        kinds = frozenset(self.event_kinds)

        def checked(time_s: float, kind: str, position, detail: str = "") -> None:
            if kind not in kinds:
                raise ValueError(
                    f"policy {self.name!r} records undeclared event {kind!r}: add it to event_kinds"
                )
            emit(time_s, kind, position, detail)

        return checked

    @classmethod
    def parse_settings(cls, raw: Any, source: Any = None) -> StrictModel | None:
        """`ssa.settings` as this policy's settings_model (kept as it is when already parsed)."""
        model = cls.settings_model
        if model is None:
            if raw:
                raise ConfigError(source, "ssa.settings", f"policy {cls.name!r} takes no settings")
            return None
        if isinstance(raw, model):
            return raw
        return parse_model(model, raw, source, prefix="ssa.settings")

    @classmethod
    def fits(cls, vehicle, ssa_cfg) -> str | None:  # noqa: ARG003
        """None when the policy can fly `vehicle` with these SSA settings, else why not."""
        return None

    def decide(self, frame: FrameInput) -> FrameOutcome:
        """on_frame, then the events of the outcome's transitions (what the loop calls)."""
        out = self.on_frame(frame)
        prev, s, est, emit = self._last, frame.state, frame.est, self.ctx.emit
        t, p = frame.time_s, s.position_enu_m
        if out.climbing != prev.climbing:
            emit(t, "climb_start" if out.climbing else "climb_stop", p, f"{s.height_m:.1f}")
        if out.refused and not prev.refused:
            emit(t, "uncertainty_refusal", p, f"fraction {frame.detection.uncertain_fraction:.2f}")
        if out.gated and not prev.gated:
            emit(t, "attitude_refusal", p,
                 f"roll {math.degrees(est.roll_rad):.1f} pitch {math.degrees(est.pitch_rad):.1f} deg")  # fmt: skip
        self._last = out
        return out

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        raise NotImplementedError

    def preview(self, frame: FrameInput) -> bool:
        """The avoid / go-on decision the policy would take on `frame`, without changing its state (what
        ssa_sim.envs' SSA baseline agent plays)."""
        raise NotImplementedError

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        return NavCommand(target_enu_m, cruise_speed_mps, None)

    def height_ref_m(self, cmd: NavCommand | None) -> float:
        """The height the guidance is flying to (logged as height_ref_m)."""
        return self.ctx.mission.height_ref_m

    def telemetry(self, outcome: FrameOutcome, detection: Any) -> tuple:
        """The values of `telemetry_columns` for a trajectory row: the last frame's outcome and detection
        (None before the first frame)."""
        if detection is None:
            return NAN, int(outcome.climbing), 0, int(outcome.refused or outcome.gated), NAN, NAN
        return (outcome.theta_r_rad, int(outcome.climbing), int(detection.above_threshold),
                int(outcome.refused or outcome.gated), NAN, NAN)  # fmt: skip

    def video_labels(self, outcome: FrameOutcome) -> tuple[str, str]:
        """(text appended to the onboard video's status line, banner at its bottom; "" = none)."""
        return "", "ASCEND" if outcome.climbing else ""

    def on_waypoint(self, index: int, forced_height: bool) -> None:
        """A waypoint became active; forced_height: it forces a height (the stars of Fig. 9)."""

    def on_respawn(self, height_m: float) -> None:
        """The vehicle was put back at `height_m` after a crash."""

    def crash_detail(self, time_s: float, obstacle: str) -> str:
        """Text appended to the crash event's detail (it may emit events of its own first)."""
        return ""

    def summary(self) -> dict:
        """Extra keys of summary.json."""
        return {}
