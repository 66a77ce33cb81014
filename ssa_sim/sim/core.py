"""The steppable closed loop: `reset(seed)`, then `step()` advances one camera frame.

    sim = Simulation(cfg)                 # parts from the registries, or pass vehicle=, renderer=, segmenter=
    sim.reset(seed=3)
    while not sim.loop.done:
        sim.step()    # policy on the pending frame, camera_every physics ticks, the next frame detected
    result = sim.result()

One physics tick: mission update on the estimated position -> command (policy) -> observers' on_log at
the trajectory rate -> vehicle.step -> collision (crash: the policy's detail, then the crash rule:
respawn or stop) -> sensors -> estimator -> stop rules. A camera frame renders from the TRUE pose, segments, projects the horizon
from the ESTIMATED attitude (with_state) or (0, 0) (no_state) and hands the detection to the policy.
Time is `tick / physics_hz` on an integer counter. The loop names no vehicle and no policy kind: those
come from the registries (ssa_sim.vehicles.registry, ssa_sim.policies.registry, ssa_sim.vision.registry).
What the policy adds to the trajectory and the video it declares itself (ssa_sim.policies.base).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from ssa_sim.errors import ConfigError, DivergedError
from ssa_sim.estimation import Estimator
from ssa_sim.frames import rot_enu_from_body
from ssa_sim.perception.detector import SsaPerception
from ssa_sim.policies.base import FrameInput, PolicyContext
from ssa_sim.policies.registry import make_policy
from ssa_sim.rates import ticks_per
from ssa_sim.render.camera_effects import CameraEffects
from ssa_sim.sensors import SensorSuite
from ssa_sim.sim import parts
from ssa_sim.sim.crash import CrashRule, crash_rule
from ssa_sim.sim.experiment import ExperimentConfig
from ssa_sim.sim.mission import Mission
from ssa_sim.sim.observers import CameraFrame, Observer, TrajectoryRecorder
from ssa_sim.sim.state import CapturedFrame, LoopState, PendingFrame, RunResult
from ssa_sim.sim.stops import StopRule, default_stop_rules
from ssa_sim.state import VehicleState
from ssa_sim.world.wind import attach_wind

log = logging.getLogger(__name__)


class Simulation:
    """One configured run; heavy parts (world, renderer, segmenter) are cached per process."""

    def __init__(self, cfg: ExperimentConfig, *, vehicle=None, renderer=None, segmenter=None,
                 observers: Sequence[Observer] = (), stop_rules: Sequence[StopRule] | None = None,
                 on_crash: CrashRule | None = None):  # fmt: skip
        self.cfg = cfg
        self.world = parts.cached_world(cfg.world_path())
        self._own_vehicle = vehicle is None
        self.vehicle = parts.build_vehicle(cfg) if vehicle is None else vehicle
        self.physics_hz = float(self.vehicle.physics_hz)
        if cfg.rates.physics_hz is not None and abs(cfg.rates.physics_hz - self.physics_hz) > 1e-9:
            raise ConfigError("experiment", "rates.physics_hz",
                              f"{cfg.rates.physics_hz:g} Hz differs from the vehicle's {self.physics_hz:g} Hz")  # fmt: skip
        self.dt_s = 1.0 / self.physics_hz
        self.camera_every = ticks_per(cfg.rates.camera_hz, self.physics_hz, "rates.camera_hz")
        self.log_every = ticks_per(cfg.output.trajectory_hz, self.physics_hz, "output.trajectory_hz")
        self.camera_dt_s = self.camera_every * self.dt_s
        self.n_ticks = int(math.floor(cfg.duration_s * self.physics_hz + 1e-9))
        self.renderer = parts.build_renderer(cfg, self.world) if renderer is None else renderer
        self.segmenter = parts.build_segmenter(cfg) if segmenter is None else segmenter
        self.perception = SsaPerception(cfg.camera.ssa_model(), cfg.ssa)
        self.effects = CameraEffects(cfg.camera.effects, cfg.seed)
        self.effects.set_focal(cfg.camera.model().fx)
        self.radius_m = float(self.vehicle.body_radius_m)
        self.recorder_observer = TrajectoryRecorder()
        self.observers: list[Observer] = [self.recorder_observer, *observers]
        rules = default_stop_rules(cfg, self.n_ticks) if stop_rules is None else list(stop_rules)
        self._rules = {ph: [r for r in rules if r.phase == ph] for ph in ("before_command", "after_tick")}
        self.crash_rule = crash_rule(cfg) if on_crash is None else on_crash
        self.loop: LoopState | None = None
        self.tick_end_s = 0.0

    # ---- time and events ---------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self.loop.tick * self.dt_s

    @property
    def recorder(self):
        return self.recorder_observer.recorder

    def emit(self, time_s: float, kind: str, position, detail: str = "") -> None:
        """Record an event (time_s, kind, x, y, z, detail) with every observer."""
        p = (math.nan,) * 3 if position is None else tuple(float(v) for v in position[:3])
        ev = (float(time_s), kind, *p, detail)
        for o in self.observers:
            o.on_event(self, ev)

    # ---- set-up ------------------------------------------------------------------------------------
    def initial_state(self) -> VehicleState:
        cfg, m = self.cfg, self.mission
        pos = np.array(
            cfg.start.position_enu_m if cfg.start.position_enu_m is not None else m.start_position(),
            dtype=float,
        )
        yaw = cfg.start.yaw_rad if cfg.start.yaw_rad is not None else m.start_heading()
        speed = cfg.start.speed_mps if cfg.start.speed_mps is not None else cfg.cruise_speed_mps
        return self.vehicle.initial_state(pos, float(yaw), speed)

    def reset(self, seed: int | None = None) -> LoopState:
        """Start the run afresh (a new seed re-seeds every noise source); renders the first frame."""
        if seed is not None and int(seed) != self.cfg.seed:
            self.cfg = self.cfg.model_copy(update={"seed": int(seed)})
            if self._own_vehicle:
                self.vehicle = parts.build_vehicle(self.cfg)
        cfg = self.cfg
        self.mission = Mission(cfg.mission)
        self.sensors = SensorSuite(cfg.sensors, cfg.seed, self.physics_hz)
        self.estimator = Estimator(cfg.estimator, self.physics_hz, cfg.seed)  # seed: injected noise only
        self.perception.reset()
        self.effects.reset(cfg.seed)
        ctx = PolicyContext(
            cfg, self.vehicle, self.mission, self.world, self.perception, self.camera_dt_s, self.emit
        )
        self.policy = make_policy(cfg.ssa.policy, ctx, "experiment")
        attach_wind(self.vehicle, cfg.wind, cfg.seed)  # calm air: nothing is set or drawn
        self.vehicle.reset(self.initial_state())
        state = self.vehicle.state
        self.estimator.reset(state)
        self.loop = LoopState(state=state, est=self.estimator.step(self.sensors.step(0, state)))
        for o in self.observers:
            o.on_reset(self)
        self._perceive()
        return self.loop

    # ---- stepping ----------------------------------------------------------------------------------
    def step(self, action: Any = None) -> LoopState:
        """The policy decides on the pending frame (with `action` from an agent, if any), then the
        physics runs up to the next camera frame, which is rendered and detected."""
        L = self.loop
        if L is None or L.done:
            raise RuntimeError("the run has ended (or not started): call reset()")
        if L.wall_start_s is None:
            L.wall_start_s = time.perf_counter()
        self._decide(action)
        while True:
            self._tick()
            if L.done or L.tick % self.camera_every == 0:
                break
        if not L.done:
            self._perceive()
        return L

    def run(self) -> RunResult:
        """reset() unless already reset, then step to the end."""
        if self.loop is None or self.loop.done:
            self.reset()
        while not self.loop.done:
            self.step()
        return self.result()

    def result(self) -> RunResult:
        L, m = self.loop, self.mission
        return RunResult(self.recorder, self.time_s, L.wall_s, m.reached, m.n_waypoints, m.completed,
                         L.stop_reason, L.frames, self.policy.summary(), self.policy.signal_plot)  # fmt: skip

    # ---- one camera frame --------------------------------------------------------------------------
    def _perceive(self) -> None:
        L = self.loop
        s, est = L.state, L.est
        frame = self.renderer.render(s.position_enu_m, s.roll_rad, s.pitch_rad, s.yaw_rad)
        if self.effects.active:  # what the real camera makes of the rendered light
            v_body = rot_enu_from_body(s.roll_rad, s.pitch_rad, s.yaw_rad).T @ s.velocity_enu_mps
            rgb = self.effects.apply(frame.rgb, dt_s=self.camera_dt_s, body_rates_radps=s.body_rates_radps,
                                     velocity_body_mps=v_body, depth_m=frame.depth_m)  # fmt: skip
            frame = CapturedFrame(rgb, self.effects.warp_mask(frame.sky_mask), frame.depth_m)
        sky, unc = self.segmenter.segment_frame(frame)
        att_std = float(max(est.attitude_std_rad[0], est.attitude_std_rad[1]))  # horizon band's width
        det = self.perception.process(sky, unc, est.roll_rad, est.pitch_rad, self.camera_dt_s, att_std)
        L.pending = PendingFrame(self.time_s, frame, sky, unc, det)

    def frame_input(self, action: Any = None) -> FrameInput:
        """The pending frame as the policy sees it."""
        L, cfg = self.loop, self.cfg
        t = L.pending.time_s
        return FrameInput(
            t, L.state, L.est, L.pending.detection, cfg.avoidance and t >= cfg.avoidance_after_s, action
        )

    def _decide(self, action: Any) -> None:
        L = self.loop
        pf = L.pending
        L.frames += 1
        out = self.policy.decide(self.frame_input(action))  # the policy records its own events
        L.detection, L.outcome, L.cmd = pf.detection, out, None
        label, banner = self.policy.video_labels(out)
        frame = CameraFrame(pf.time_s, pf.frame.rgb, pf.sky, pf.detection, out.climbing, label, banner)
        for o in self.observers:
            o.on_frame(self, frame)

    # ---- one physics tick --------------------------------------------------------------------------
    def _tick(self) -> None:
        L, cfg, mission = self.loop, self.cfg, self.mission
        dt, tick = self.dt_s, self.loop.tick
        t = tick * dt
        for ev in mission.update(L.est.position_enu_m, t):
            self.emit(t, ev.kind, L.state.position_enu_m, f"{ev.index} {ev.label}".strip())
            if ev.kind == "waypoint":
                self.policy.on_waypoint(ev.index, mission.waypoints[ev.index].height_m is not None)
            L.cmd = None
        if self._stop("before_command"):
            return
        if L.cmd is None or self.policy.command_each_tick:
            L.cmd = self.policy.command(mission.target_enu(), L.est, cfg.cruise_speed_mps)
        if tick % self.log_every == 0:
            for o in self.observers:
                o.on_log(self)
        prev = L.state.position_enu_m.copy()
        L.state = state = self.vehicle.step(L.cmd, L.est, dt)
        self.tick_end_s = t + dt
        hit = self.world.collide_segment(prev, state.position_enu_m, self.radius_m)
        if hit is not None:
            state = self._crash(hit, state, t + dt)
            if state is None:
                return
        L.est = self.estimator.step(self.sensors.step(tick + 1, state))
        if not math.isfinite(state.height_m):
            raise DivergedError(f"non-finite vehicle state at t = {t:.2f} s")
        L.tick = tick + 1
        self._stop("after_tick")

    def _crash(self, hit, state: VehicleState, t: float) -> VehicleState | None:
        """Record the crash (with the policy's detail), then the crash rule: the state to go on from, or
        None when it ended the run."""
        where = np.asarray(hit.point, dtype=float)
        self.emit(t, "crash", where, str(hit.obstacle) + self.policy.crash_detail(t, hit.obstacle))
        log.info("crash into %s at (%.0f, %.0f, %.1f) m, t = %.1f s", hit.obstacle, *where, t)
        new = self.crash_rule.handle(self, state, t)
        if new is None:
            self.loop.tick += 1
            self._finish("crash")
            return None
        self.loop.state, self.loop.cmd = new, None
        return new

    def _stop(self, phase: str) -> bool:
        for rule in self._rules[phase]:
            reason = rule.check(self)
            if reason is not None:
                self._finish(reason)
                return True
        return False

    def _finish(self, reason: str) -> None:
        L = self.loop
        L.done, L.stop_reason = True, reason
        if L.wall_start_s is not None:
            L.wall_s = time.perf_counter() - L.wall_start_s
        for o in self.observers:
            o.on_end(self)
