"""Observers of a run: what watches the loop without steering it (dm_control's observables, Gymnasium's
wrappers). The loop calls, on every observer it was given:

    on_reset(sim)            after reset(), before the first step
    on_frame(sim, frame)     each camera frame, after the policy decided (a CameraFrame)
    on_log(sim)              at the trajectory rate (output.trajectory_hz), before the physics tick
    on_event(sim, event)     every event (time_s, kind, x, y, z, detail)
    on_end(sim)              when a stop rule ended the run
    close()                  after the run, also a failed one

TrajectoryRecorder (trajectory.csv and events.csv), ProgressBar (tqdm) and VideoObserver (onboard.mp4)
are the shipped ones; StageTimer, attached by `bench loop`, wraps the loop's parts for the per-stage split.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ssa_sim.atomic import raise_if_interrupted
from ssa_sim.sim.recorder import Recorder, trajectory_columns

NAN = math.nan


@dataclass
class CameraFrame:
    """One camera frame and what was decided on it: avoiding (the policy's outcome), and the policy's
    labels for the onboard video (status text, banner; "" = none)."""

    time_s: float
    rgb: np.ndarray
    sky_mask: np.ndarray
    detection: object  # ssa_sim.perception.detector.Detection
    avoiding: bool
    label: str = ""
    banner: str = ""


class Observer:
    def on_reset(self, sim) -> None: ...

    def on_frame(self, sim, frame: CameraFrame) -> None: ...

    def on_log(self, sim) -> None: ...

    def on_event(self, sim, event: tuple) -> None: ...

    def on_end(self, sim) -> None: ...

    def close(self) -> None:
        """Release what the observer holds (also after a failed run)."""


class TrajectoryRecorder(Observer):
    """Rows of the core's columns and the policy's telemetry at the log rate, every event, and a last row
    where the run ended."""

    def __init__(self):
        self.recorder = Recorder()

    def on_reset(self, sim) -> None:
        self.recorder = Recorder(trajectory_columns([c.name for c in sim.policy.telemetry_columns]))

    def on_log(self, sim) -> None:
        self.recorder.add_row(self.row(sim, sim.time_s))

    def on_event(self, sim, event: tuple) -> None:
        self.recorder.events.append(event)

    def on_end(self, sim) -> None:
        rows = self.recorder.rows
        if not rows or rows[-1][0] < sim.time_s - 1e-9:
            self.recorder.add_row(self.row(sim, sim.time_s))

    @staticmethod
    def row(sim, t: float) -> tuple:
        L = sim.loop
        state, est, cmd, det, out = L.state, L.est, L.cmd, L.detection, L.outcome
        p, v = state.position_enu_m, state.velocity_enu_mps
        ep = est.position_enu_m
        if cmd is not None:
            c = cmd.target_enu_m
            cmd_vals = (float(c[0]), float(c[1]), float(c[2]), float(cmd.speed_mps),
                        NAN if cmd.climb_rate_mps is None else float(cmd.climb_rate_mps))  # fmt: skip
        else:
            cmd_vals = (NAN,) * 5
        det_vals = (NAN,) * 3 if det is None else (det.s_all, det.s_b_max, det.uncertainty_sum)
        x, y = float(p[0]), float(p[1])
        return (
            round(t, 9), x, y, float(p[2]), float(v[0]), float(v[1]), float(v[2]),
            state.roll_rad, state.pitch_rad, state.yaw_rad,
            float(ep[0]), float(ep[1]), float(ep[2]), est.roll_rad, est.pitch_rad, est.yaw_rad,
            *cmd_vals,
            sim.policy.height_ref_m(cmd),
            sim.mission.target_index,
            *det_vals,
            *sim.policy.telemetry(out, det),
            float(sim.world.top_height_m(x, y, 0.0)),
        )  # fmt: skip


class ProgressBar(Observer):
    """A tqdm bar in simulated seconds."""

    def __init__(self, total_s: float, desc: str = ""):
        self.total_s, self.desc, self._bar = float(total_s), desc, None

    def on_reset(self, sim) -> None:
        from tqdm import tqdm

        self.close()
        self._bar = tqdm(
            total=round(self.total_s), unit="sim s", desc=self.desc, leave=False, mininterval=0.5
        )

    def on_frame(self, sim, frame: CameraFrame) -> None:
        n = int(frame.time_s)
        if self._bar is not None and n > self._bar.n:
            self._bar.update(n - self._bar.n)

    def on_end(self, sim) -> None:
        self.close()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


class SignalCheck(Observer):
    """Re-raises a SIGINT / SIGTERM that a library swallowed (ssa_sim.atomic), once per camera frame."""

    def on_frame(self, sim, frame: CameraFrame) -> None:
        raise_if_interrupted()


class VideoObserver(Observer):
    """Feeds every camera frame to a sink such as ssa_sim.sim.video.OnboardVideo."""

    def __init__(self, sink):
        self.sink = sink

    def on_frame(self, sim, frame: CameraFrame) -> None:
        self.sink(frame)


class StageTimer(Observer):
    """Wall time per stage of the loop, for `bench loop`: on each reset it wraps the run's parts
    (renderer, camera effects, segmenter, perception, policy, vehicle, sensors, estimator, observers) so
    that their calls add to a stage; the loop itself knows nothing of it."""

    STAGES = ("render", "camera", "segment", "ssa", "physics", "logging")
    PARTS = {
        "renderer": {"render": "render"},
        "effects": {"apply": "camera", "warp_mask": "camera"},
        "segmenter": {"segment_frame": "segment"},
        "perception": {"process": "ssa"},
        "policy": {"decide": "ssa", "command": "ssa"},
        "vehicle": {"step": "physics"},
        "world": {"collide_segment": "physics"},
        "sensors": {"step": "physics"},
        "estimator": {"step": "physics"},
    }
    OBSERVER_CALLS = {"on_frame": "logging", "on_log": "logging"}

    def __init__(self):
        self.seconds = dict.fromkeys(self.STAGES, 0.0)

    def on_reset(self, sim) -> None:
        for attr, calls in self.PARTS.items():
            part = getattr(sim, attr)
            if not isinstance(part, _Timed):
                setattr(sim, attr, _Timed(part, self.seconds, calls))
        sim.observers = [o if o is self or isinstance(o, _Timed) else _Timed(o, self.seconds, self.OBSERVER_CALLS)
                         for o in sim.observers]  # fmt: skip


class _Timed:
    """A part whose named methods add their wall time to seconds[stage]; everything else passes through."""

    def __init__(self, target, seconds: dict[str, float], calls: dict[str, str]):
        object.__setattr__(self, "_target", target)
        object.__setattr__(self, "_seconds", seconds)
        object.__setattr__(self, "_calls", calls)

    def __getattr__(self, name: str):
        attr = getattr(self._target, name)
        stage = self._calls.get(name)
        if stage is None:
            return attr
        seconds = self._seconds

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return attr(*args, **kwargs)
            finally:
                seconds[stage] += time.perf_counter() - t0

        return timed

    def __setattr__(self, name: str, value) -> None:
        setattr(self._target, name, value)
