"""What a run holds while it steps (LoopState), the frame waiting for the policy, and the result."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ssa_sim.policies.base import FrameOutcome
from ssa_sim.state import NavCommand, VehicleState


@dataclass(frozen=True)
class CapturedFrame:
    """A rendered frame after the camera model: what the camera delivered, its sky mask through the lens."""

    rgb: np.ndarray
    sky_mask: np.ndarray
    depth_m: np.ndarray


@dataclass
class PendingFrame:
    """A camera frame rendered and detected, waiting for the policy (the observation of a step)."""

    time_s: float
    frame: Any  # the renderer's Frame (rgb, sky_mask, depth_m)
    sky: np.ndarray
    uncertainty: np.ndarray | None
    detection: Any


@dataclass
class LoopState:
    """Everything that changes during a run."""

    state: VehicleState
    est: Any
    tick: int = 0
    cmd: NavCommand | None = None
    detection: Any = None
    outcome: FrameOutcome = field(default_factory=FrameOutcome)
    pending: PendingFrame | None = None
    frames: int = 0
    done: bool = False
    stop_reason: str = ""
    wall_start_s: float | None = None
    wall_s: float = 0.0


@dataclass
class RunResult:
    recorder: Any
    sim_time_s: float
    wall_time_s: float
    waypoints_reached: int
    waypoints_total: int
    completed: bool
    stop_reason: str
    camera_frames: int
    policy_summary: dict
    signal_plot: Any  # the policy's SignalPlot, or None
