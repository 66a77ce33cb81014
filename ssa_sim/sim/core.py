"""The steppable closed loop: `reset(seed)`, then `step()` advances one camera frame.

    sim = Simulation(cfg)                 # parts from the registries, or pass vehicle=, renderer=, segmenter=
    sim.reset(seed=3)
    while not sim.loop.done:
        sim.step()    # policy on the pending frame, camera_every physics ticks, the next frame detected
    result = sim.result()

One physics tick: mission update on the estimated position -> command (policy) -> observers' on_log at
the trajectory rate -> vehicle.step -> collision (crash: the policy's detail, respawn or stop) -> sensors
-> estimator -> stop rules. A camera frame renders from the TRUE pose, segments, projects the horizon
from the ESTIMATED attitude (with_state) or (0, 0) (no_state) and hands the detection to the policy.
Time is `tick / physics_hz` on an integer counter. The loop names no vehicle and no policy kind: those
come from the registries (ssa_sim.vehicles.registry, ssa_sim.policies.registry, ssa_sim.vision.registry).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from ssa_sim.errors import ConfigError, DivergedError
from ssa_sim.frames import rot_enu_from_body
from ssa_sim.policies.base import FrameInput, PolicyContext
from ssa_sim.policies.registry import make_policy
from ssa_sim.rates import ticks_per
from ssa_sim.render.camera_effects import CameraEffects
from ssa_sim.sim import parts
from ssa_sim.sim.experiment import ExperimentConfig
from ssa_sim.sim.observers import CameraFrame, Observer, StageTimer, TrajectoryRecorder
from ssa_sim.sim.state import CapturedFrame, LoopState, PendingFrame, RunResult
from ssa_sim.sim.stops import StopRule, default_stop_rules
from ssa_sim.state import VehicleState

log = logging.getLogger(__name__)


class Simulation:
    """One configured run; heavy parts (world, renderer, segmenter) are cached per process."""

    def __init__(self, cfg: ExperimentConfig, *, vehicle=None, renderer=None, segmenter=None,
                 observers: Sequence[Observer] = (), stop_rules: Sequence[StopRule] | None = None,
                 timer: StageTimer | None = None):  # fmt: skip
        from ssa_sim.perception import SsaPerception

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
        self._rules = {
            ph: [r for r in rules if r.phase == ph] for ph in ("before_command", "crash", "after_tick")
        }
        self.timer = timer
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
        from ssa_sim.estimation import Estimator
        from ssa_sim.sensors import SensorSuite
        from ssa_sim.sim.mission import Mission
        from ssa_sim.world.wind import attach_wind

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
                         L.stop_reason, L.frames, self.policy.summary(), self.policy.signal_threshold)  # fmt: skip

    # ---- one camera frame --------------------------------------------------------------------------
    def _perceive(self) -> None:
        L, tm = self.loop, self.timer
        s, est = L.state, L.est
        if tm:
            tm.start()
        frame = self.renderer.render(s.position_enu_m, s.roll_rad, s.pitch_rad, s.yaw_rad)
        if tm:
            tm.lap("render")
        if self.effects.active:  # what the real camera makes of the rendered light
            v_body = rot_enu_from_body(s.roll_rad, s.pitch_rad, s.yaw_rad).T @ s.velocity_enu_mps
            rgb = self.effects.apply(frame.rgb, dt_s=self.camera_dt_s, body_rates_radps=s.body_rates_radps,
                                     velocity_body_mps=v_body, depth_m=frame.depth_m)  # fmt: skip
            frame = CapturedFrame(rgb, self.effects.warp_mask(frame.sky_mask), frame.depth_m)
            if tm:
                tm.lap("camera")
        sky, unc = self.segmenter.segment_frame(frame)
        if tm:
            tm.lap("segment")
        det = self.perception.process(sky, unc, est.roll_rad, est.pitch_rad, self.camera_dt_s)
        if tm:
            tm.lap("ssa")
        L.pending = PendingFrame(self.time_s, frame, sky, unc, det)

    def frame_input(self, action: Any = None) -> FrameInput:
        """The pending frame as the policy sees it."""
        L, cfg = self.loop, self.cfg
        t = L.pending.time_s
        return FrameInput(
            t, L.state, L.est, L.pending.detection, cfg.avoidance and t >= cfg.avoidance_after_s, action
        )

    def _decide(self, action: Any) -> None:
        L, tm = self.loop, self.timer
        if tm:
            tm.start()
        pf, s, est, det = L.pending, L.state, L.est, L.pending.detection
        t = pf.time_s
        L.frames += 1
        out = self.policy.on_frame(self.frame_input(action))
        prev, p = L.outcome, s.position_enu_m
        if out.climbing != prev.climbing:
            self.emit(t, "climb_start" if out.climbing else "climb_stop", p, f"{s.height_m:.1f}")
        if out.refused and not prev.refused:
            self.emit(t, "uncertainty_refusal", p, f"fraction {det.uncertain_fraction:.2f}")
        if out.gated and not prev.gated:
            self.emit(t, "attitude_refusal", p,
                      f"roll {math.degrees(est.roll_rad):.1f} pitch {math.degrees(est.pitch_rad):.1f} deg")  # fmt: skip
        L.detection, L.outcome, L.cmd = det, out, None
        if tm:
            tm.lap("ssa")
        frame = CameraFrame(t, pf.frame.rgb, pf.sky, det, out.climbing, out.adc)
        for o in self.observers:
            o.on_frame(self, frame)
        if tm:
            tm.lap("logging")

    # ---- one physics tick --------------------------------------------------------------------------
    def _tick(self) -> None:
        L, cfg, mission, tm = self.loop, self.cfg, self.mission, self.timer
        dt, tick = self.dt_s, self.loop.tick
        t = tick * dt
        if tm:
            tm.start()
        for ev in mission.update(L.est.position_enu_m, t):
            self.emit(t, ev.kind, L.state.position_enu_m, f"{ev.index} {ev.label}".strip())
            if ev.kind == "waypoint":
                self.policy.on_waypoint(ev.index, mission.waypoints[ev.index].height_m is not None)
            L.cmd = None
        if self._stop("before_command"):
            return
        if L.cmd is None or self.policy.command_each_tick:
            L.cmd = self.policy.command(mission.target_enu(), L.est, cfg.cruise_speed_mps)
        if tm:
            tm.lap("ssa")
        if tick % self.log_every == 0:
            for o in self.observers:
                o.on_log(self)
            if tm:
                tm.lap("logging")
        prev = L.state.position_enu_m.copy()
        L.state = state = self.vehicle.step(L.cmd, L.est, dt)
        self.tick_end_s = t + dt
        hit = self.world.collide_segment(prev, state.position_enu_m, self.radius_m)
        if hit is not None:
            where = np.asarray(hit.point, dtype=float)
            detail = str(hit.obstacle) + self.policy.crash_detail(t + dt, hit.obstacle)
            self.emit(t + dt, "crash", where, detail)
            log.info("crash into %s at (%.0f, %.0f, %.1f) m, t = %.1f s", hit.obstacle, *where, t + dt)
            if self._stop("crash", advance=True):
                return
            L.state = state = self._respawn(state, t + dt)
            self.sensors.relocate(state)  # the GPS's latency buffer must not report the pre-crash place
            self.estimator.reset(state, keep_calibration=True)  # same airframe: keep learnt biases
            L.cmd = None
        L.est = self.estimator.step(self.sensors.step(tick + 1, state))
        if not math.isfinite(state.height_m):
            raise DivergedError(f"non-finite vehicle state at t = {t:.2f} s")
        L.tick = tick + 1
        if tm:
            tm.lap("physics")
        self._stop("after_tick")

    def _stop(self, phase: str, advance: bool = False) -> bool:
        for rule in self._rules[phase]:
            reason = rule.check(self)
            if reason is not None:
                if advance:
                    self.loop.tick += 1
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

    def _respawn(self, state: VehicleState, t: float) -> VehicleState:
        """Put the vehicle `respawn_margin_m` above the highest obstacle within `respawn_clear_radius_m`
        (at least its body radius), and make the height stick."""
        x, y = float(state.position_enu_m[0]), float(state.position_enu_m[1])
        clear_r = max(self.radius_m, self.cfg.crash.respawn_clear_radius_m)
        top = float(self.world.top_height_m(x, y, clear_r))
        z = max(top, 0.0) + self.cfg.crash.respawn_margin_m + self.radius_m
        self.vehicle.teleport(np.array([x, y, z]))
        new = self.vehicle.state
        self.emit(t, "respawn", new.position_enu_m, f"{z:.1f}")
        self.policy.on_respawn(z)
        self.mission.raise_height_to(z)
        return new
