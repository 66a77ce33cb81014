"""The closed loop: vehicle, sensors, estimator, camera, segmentation, SSA and mission on one tick counter.

Rates (checked at construction; each must be a whole divisor of the physics rate):
- physics at the vehicle's rate (120 Hz): vehicle.step -> true state -> sensors -> estimator -> crash check;
- camera every `camera_every` ticks (30 Hz): render from the TRUE camera pose -> segment -> horizon from
  the ESTIMATED (theta, phi) (with_state) or (0, 0) (no_state) -> bins -> low-pass -> thresholds ->
  policy. The resulting command is flown until the next camera tick (re-targeted when the mission moves
  on to the next waypoint);
- trajectory logging every `log_every` ticks (10 Hz).
Time is `tick / physics_hz`: an integer counter, so no float drift.

Helicopter: RotorcraftPolicy decides ascend (+ slow to 0.2 m/s) and holds the height reached.
Fixed wing: the camera side only sends (max S_b, S_all) over the AdcLink; FixedWingPolicy raises the
next waypoint's height (the mission's height reference). theta_r > theta_max(alpha) is logged
(`theta_r_exceeds_max`), theta_r being the highest obstacle pixel of the centre bins above the world
horizontal (level-horizon elevation + estimated pitch + any mount tilt the SSA side does not know) and
alpha low-passed (ssa.fixed_wing.alpha_filter_tau_s).
Fixed-wing crash explanation: a crash is "explained by theta_r > theta_max" (crash detail
`theta_r>theta_max yes`, a `crash_explained` event, summary `crashes_explained_by_theta_r`) when the flag
was raised at ANY camera frame in the last ssa.fixed_wing.explain_window_s (10 s, ~120 m) before the
crash, after the previous crash/respawn and at least explain_min_lead_s (0.5 s, 6 m) before the impact -
i.e. on the approach (not in the impact frames, where any wall looks steep) the camera saw an obstacle
top steeper than the aircraft can climb. The detail also gives the geometric check: the TRUE relative pitch from the
aircraft to the crashed-into obstacle's top at the first SSA trigger in that window with that top above
the aircraft (its first detection; "flown down onto it" when it was below the aircraft) against theta_max
then (`crash_explained_geometric` event when it exceeded it: the obstacle was already too steep when the
SSA first reacted, so no climb policy could have cleared it).

Crash: world.collide_segment(previous position, position, body radius) on every tick. By default the
crash is recorded, the vehicle is put `respawn_margin_m` above the obstacle and the run goes on, so
that the crashes along a path can be counted as in the paper; `crash.stop_on_crash` ends the run.
"""

from __future__ import annotations

import collections
import functools
import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ssa_sim.errors import ConfigError
from ssa_sim.frames import forward_enu
from ssa_sim.sim.experiment import ExperimentConfig
from ssa_sim.sim.mission import Mission
from ssa_sim.sim.recorder import Recorder
from ssa_sim.vehicles.state import NavCommand, VehicleState

log = logging.getLogger(__name__)

NAN = math.nan


def ticks_per(rate_hz: float, physics_hz: float, field: str) -> int:
    """Whole number of physics ticks per sample of `rate_hz`; ConfigError if it does not divide."""
    k = physics_hz / rate_hz
    n = int(round(k))
    if n < 1 or abs(k - n) > 1e-9 * max(1.0, k):
        raise ConfigError("experiment", field, f"{rate_hz:g} Hz must divide the physics rate {physics_hz:g} Hz")
    return n


# ---- per-process caches: a sweep worker loads the world, builds the renderer and the segmenter once ----
_WORLDS: dict[tuple[str, int], object] = {}


def cached_world(path):
    """load_world(path), cached per process on (resolved path, modification time)."""
    from pathlib import Path

    from ssa_sim.world import load_world

    p = Path(path).resolve()
    key = (str(p), p.stat().st_mtime_ns)
    w = _WORLDS.get(key)
    if w is None:
        w = _WORLDS[key] = load_world(p)
    return w


@functools.lru_cache(maxsize=8)
def cached_segmenter(name: str):
    from ssa_sim.vision.segmenter import load_segmenter

    return load_segmenter(name)


def _get_renderer(world, camera, sky: str, seed: int):
    # Looked up at call time so that tests can stand in for the renderer (ssa_sim.render.get_renderer).
    import ssa_sim.render as render_pkg

    fn = getattr(render_pkg, "get_renderer", None)
    if fn is None:
        from ssa_sim.render.renderer import get_renderer as fn
    return fn(world, camera, sky, seed)


@dataclass
class CameraTick:
    """What one camera tick saw and decided (handed to the video writer)."""

    time_s: float
    rgb: np.ndarray
    sky_mask: np.ndarray
    detection: object
    ascend: bool
    adc: tuple[int, int] | None


@dataclass
class RunResult:
    recorder: Recorder
    sim_time_s: float
    wall_time_s: float
    waypoints_reached: int
    waypoints_total: int
    completed: bool
    stop_reason: str
    camera_frames: int


class Simulation:
    """One configured run. Build it, then `run()`; heavy parts (renderer, segmenter) are cached per process."""

    def __init__(self, cfg: ExperimentConfig, *, camera_sink: Callable[[CameraTick], None] | None = None):
        from ssa_sim.estimation import Estimator
        from ssa_sim.sensors import SensorSuite
        from ssa_sim.ssa import AdcLink, FixedWingPolicy, RotorcraftPolicy, SsaPerception
        from ssa_sim.vehicles import make_vehicle

        self.cfg = cfg
        self.camera_sink = camera_sink
        self.world = cached_world(cfg.world_path())
        self.camera = cfg.camera.model()
        self.vehicle = make_vehicle(cfg.vehicle.kind, params=cfg.vehicle.params, seed=cfg.seed)
        self.physics_hz = float(self.vehicle.physics_hz)
        if cfg.rates.physics_hz is not None and abs(cfg.rates.physics_hz - self.physics_hz) > 1e-9:
            raise ConfigError(
                "experiment", "rates.physics_hz",
                f"{cfg.rates.physics_hz:g} Hz differs from the {cfg.vehicle.kind}'s {self.physics_hz:g} Hz",
            )  # fmt: skip
        self.dt_s = 1.0 / self.physics_hz
        self.camera_every = ticks_per(cfg.rates.camera_hz, self.physics_hz, "rates.camera_hz")
        self.log_every = ticks_per(cfg.output.trajectory_hz, self.physics_hz, "output.trajectory_hz")
        self.camera_dt_s = self.camera_every * self.dt_s
        self.n_ticks = int(math.floor(cfg.duration_s * self.physics_hz + 1e-9))

        self.sensors = SensorSuite(cfg.sensors, cfg.seed, self.physics_hz)
        self.estimator = Estimator(cfg.estimator, self.physics_hz)
        self.renderer = _get_renderer(self.world, self.camera, cfg.sky, cfg.sky_seed)
        self.segmenter = None if cfg.segmenter == "ground_truth" else cached_segmenter(cfg.segmenter)
        self.perception = SsaPerception(cfg.camera.ssa_model(), cfg.ssa)
        self.is_fixed_wing = cfg.vehicle.kind == "fixed_wing"
        if self.is_fixed_wing:
            self.link = AdcLink.for_binner(cfg.ssa.fixed_wing, self.perception.binner)
            self.fw_policy = FixedWingPolicy(cfg.ssa, getattr(self.vehicle, "theta_max_rad", None))
            self.rc_policy = None
            # The part of the camera's mount tilt the SSA side does not know (ssa_assumes_untilted): its
            # elevations are relative to the mount it assumes, theta_r must be relative to the real one.
            self._fw_tilt_unknown_rad = cfg.camera.model().tilt_rad - cfg.camera.ssa_model().tilt_rad
            # Camera frames of the last explain_window_s (since the last crash): (t, position, triggered,
            # flag, theta_max) for the crash explanation (see _fw_crash_detail).
            n_hist = int(math.ceil(cfg.ssa.fixed_wing.explain_window_s / self.camera_dt_s)) + 1
            self._fw_hist: collections.deque = collections.deque(maxlen=n_hist)
        else:
            self.link = None
            self.fw_policy = None
            self.rc_policy = RotorcraftPolicy(cfg.ssa)
        self.mission = Mission(cfg.mission)
        self.radius_m = float(self.vehicle.body_radius_m)

    # ---- set-up ------------------------------------------------------------------------------------
    def initial_state(self) -> VehicleState:
        cfg = self.cfg
        pos = np.array(cfg.start.position_enu_m if cfg.start.position_enu_m is not None else self.mission.start_position(),
                       dtype=float)  # fmt: skip
        yaw = cfg.start.yaw_rad if cfg.start.yaw_rad is not None else self.mission.start_heading()
        speed = cfg.start.speed_mps if cfg.start.speed_mps is not None else cfg.cruise_speed_mps
        trimmed = getattr(self.vehicle, "trimmed_state", None)
        if trimmed is not None:  # fixed wing: start in trimmed level flight rather than at alpha = 0
            return trimmed(pos, float(yaw), float(speed))
        return VehicleState(
            time_s=0.0,
            position_enu_m=pos,
            velocity_enu_mps=speed * forward_enu(yaw),
            yaw_rad=float(yaw),
            airspeed_mps=float(speed),
        )

    # ---- the loop ----------------------------------------------------------------------------------
    def run(self, progress: bool = False) -> RunResult:
        cfg = self.cfg
        rec = Recorder()
        mission = self.mission
        world = self.world
        vehicle = self.vehicle
        sensors = self.sensors
        estimator = self.estimator
        dt = self.dt_s
        radius = self.radius_m

        self.vehicle.reset(self.initial_state())
        state = vehicle.state
        estimator.reset(state)
        est = estimator.step(sensors.step(0, state))

        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=round(cfg.duration_s), unit="sim s", desc=cfg.name, leave=False, mininterval=0.5)
        bar_every = int(round(self.physics_hz))

        detection = None
        ascend = False
        refused = False
        gated = False
        adc: tuple[int, int] | None = None
        theta_r = NAN
        theta_r_flag = False
        cmd: NavCommand | None = None
        stop_reason = "time_limit"
        frames = 0
        t_wall0 = time.perf_counter()
        tick = 0
        cruise = cfg.cruise_speed_mps
        for tick in range(self.n_ticks):
            t = tick * dt
            # -- camera tick: perception and policy ----------------------------------------------------
            if tick % self.camera_every == 0:
                frames += 1
                detection, adc, theta_r, new_ascend, new_refused, new_gated, new_flag = self._camera_tick(
                    t, state, est
                )
                p = state.position_enu_m
                if new_flag and not theta_r_flag:
                    th_max = self.fw_policy.theta_max_rad(self.fw_policy.alpha_filtered_rad)  # filtered alpha
                    rec.event(t, "theta_r_exceeds_max", p, f"theta_r {math.degrees(theta_r):.1f} deg > theta_max "
                              f"{math.degrees(th_max):.1f} deg")  # fmt: skip
                theta_r_flag = new_flag
                if new_ascend != ascend:
                    rec.event(t, "climb_start" if new_ascend else "climb_stop", p, f"{state.height_m:.1f}")
                if new_refused and not refused:
                    rec.event(t, "uncertainty_refusal", p, f"fraction {detection.uncertain_fraction:.2f}")
                if new_gated and not gated:
                    rec.event(t, "attitude_refusal", p,
                              f"roll {math.degrees(est.roll_rad):.1f} pitch {math.degrees(est.pitch_rad):.1f} deg")  # fmt: skip
                ascend, refused, gated = new_ascend, new_refused, new_gated
                cmd = None  # recompute below
            # -- mission (on the estimated position, as the autopilot knows it) ----------------------
            for ev in mission.update(est.position_enu_m, t):
                rec.event(t, ev.kind, state.position_enu_m, f"{ev.index} {ev.label}".strip())
                if ev.kind == "waypoint" and mission.waypoints[ev.index].height_m is not None:
                    if self.rc_policy is not None:
                        self.rc_policy.release_hold()  # a star forces the height back down
                cmd = None
            if mission.completed and cfg.stop.on_complete:
                stop_reason = "completed"
                break
            if cmd is None or (ascend and self.rc_policy is not None):
                cmd = self._command(ascend, est, cruise)
            # -- log -----------------------------------------------------------------------------------
            if tick % self.log_every == 0:
                rec.add_row(self._row(t, state, est, cmd, detection, ascend, refused or gated, adc, theta_r))
            # -- physics -------------------------------------------------------------------------------
            prev = state.position_enu_m.copy()
            state = vehicle.step(cmd, est, dt)
            hit = world.collide_segment(prev, state.position_enu_m, radius)
            if hit is not None:
                where = np.asarray(hit.point, dtype=float)
                detail = str(hit.obstacle)
                if self.is_fixed_wing:
                    detail += self._fw_crash_detail(rec, t + dt, hit.obstacle)
                rec.event(t + dt, "crash", where, detail)
                log.info("crash into %s at (%.0f, %.0f, %.1f) m, t = %.1f s", hit.obstacle, *where, t + dt)
                if cfg.crash.stop_on_crash:
                    stop_reason = "crash"
                    tick += 1
                    break
                state = self._respawn(state, rec, t + dt)
                sensors.relocate(state)  # the GPS's latency buffer must not report the pre-crash place
                estimator.reset(state, keep_calibration=True)  # same airframe: keep learnt biases
                cmd = None
            est = estimator.step(sensors.step(tick + 1, state))
            if not math.isfinite(state.height_m):
                from ssa_sim.errors import DivergedError

                raise DivergedError(f"non-finite vehicle state at t = {t:.2f} s")
            if state.height_m > cfg.stop.max_height_m:
                rec.event(t + dt, "height_limit", state.position_enu_m, f"{state.height_m:.1f}")
                stop_reason = "height_limit"
                tick += 1
                break
            if bar is not None and (tick + 1) % bar_every == 0:
                bar.update(1)
        else:
            tick = self.n_ticks
            rec.event(tick * dt, "time_limit", state.position_enu_m, "")
        wall = time.perf_counter() - t_wall0
        if bar is not None:
            bar.close()
        sim_time = tick * dt
        # a final row so that the trajectory ends where the run ended
        if not rec.rows or rec.rows[-1][0] < sim_time - 1e-9:
            rec.add_row(self._row(sim_time, state, est, cmd, detection, ascend, refused or gated, adc, theta_r))
        return RunResult(
            rec, sim_time, wall, mission.reached, mission.n_waypoints, mission.completed, stop_reason, frames
        )

    def _camera_tick(self, t: float, state: VehicleState, est):
        """Render, segment, detect and decide. Returns (detection, adc, theta_r, ascend, refused,
        gated, theta_r_exceeded)."""
        cfg = self.cfg
        frame = self.renderer.render(state.position_enu_m, state.roll_rad, state.pitch_rad, state.yaw_rad)
        if self.segmenter is None:
            sky = frame.sky_mask
            unc = None
        else:
            sky, unc = self.segmenter.segment(frame.rgb)
        det = self.perception.process(sky, unc, est.roll_rad, est.pitch_rad, self.camera_dt_s)
        ascend = refused = gated = flag = False
        adc = None
        theta_r = det.theta_r_centre_rad if det.theta_r_centre_rad is not None else NAN
        if self.is_fixed_wing:
            adc = self.link.encode(det)
            # theta_max(alpha) is steep in alpha: the flag uses the low-passed angle of attack.
            alpha_f = self.fw_policy.filter_alpha(state.alpha_rad, self.camera_dt_s)
            theta_max = NAN
            if self.fw_policy.theta_max is not None:
                theta_max = self.fw_policy.theta_max_rad(alpha_f)
                if det.theta_r_centre_rad is not None:
                    # theta_r from the level-horizon detection, corrected by the estimated pitch and the
                    # mount tilt the SSA side does not know: the elevation of the obstacle top above the
                    # world horizontal as the autopilot knows it.
                    theta_r = (det.theta_r_centre_rad + self._fw_tilt_unknown_rad
                               + (0.0 if cfg.ssa.use_state else est.pitch_rad))  # fmt: skip
                    flag = self.fw_policy.theta_r_exceeded(theta_r, alpha_f)
            self._fw_hist.append(
                (t, state.position_enu_m.copy(), self.fw_policy.triggered(*adc), flag, theta_max, state.airspeed_mps)
            )
            if cfg.avoidance and t >= cfg.avoidance_after_s:
                z_ref = self.mission.height_ref_m
                new_z, raised = self.fw_policy.update(
                    adc[0], adc[1], est.roll_rad, est.pitch_rad, z_ref, float(est.position_enu_m[2]),
                    self.camera_dt_s,
                )  # fmt: skip
                if raised:
                    self.mission.set_height_ref(new_z)
                ascend = raised
                gated = not raised and self.fw_policy.triggered(adc[0], adc[1])
        elif cfg.avoidance and t >= cfg.avoidance_after_s:
            decision = self.rc_policy.decide(det, est.roll_rad, est.pitch_rad)
            ascend, refused, gated = decision.ascend, decision.refused_uncertain, decision.gated
        if self.camera_sink is not None:
            self.camera_sink(CameraTick(t, frame.rgb, sky, det, ascend, adc))
        return det, adc, theta_r, ascend, refused, gated, flag

    def _fw_crash_detail(self, rec: Recorder, t: float, obstacle: str) -> str:
        """Fixed wing: is the crash explained by theta_r > theta_max? (the module docstring's definition).

        Looks at the camera frames of the last explain_window_s before the crash, after the previous
        crash (the history is cleared here, so a flag raised before a respawn explains nothing). Records a
        `crash_explained` event when a frame in that window, at least explain_min_lead_s before the
        crash, had the flag raised, and appends to the crash
        detail the flag answer plus the geometric check: the TRUE relative pitch from the aircraft to the
        crashed-into obstacle's top, atan2(top - z, horizontal distance to its footprint), at the first
        frame of the window where the SSA triggered while that top was above the aircraft (the first
        detection of this obstacle), against theta_max(filtered alpha) at that frame
        (`crash_explained_geometric`); the autopilot's steepest flight path then (asin(climb_max / V)) is
        appended for the reader.
        """
        hist = list(self._fw_hist)
        self._fw_hist.clear()
        fw = self.cfg.ssa.fixed_wing
        flagged = [h for h in hist if h[3] and h[0] <= t - fw.explain_min_lead_s + 1e-9]
        text = f" (theta_r>theta_max {'yes' if flagged else 'no'}"
        if flagged:  # the earliest flagged frame of the window
            text += f", flagged from {t - flagged[0][0]:.1f} s before"
            rec.event(t, "crash_explained", flagged[0][1], f"{obstacle} flagged from {t - flagged[0][0]:.1f} s before")
        if obstacle == "ground":
            return text + ")"
        ob = self.world.obstacle(obstacle)

        def true_theta_r(h) -> float:  # elevation of the obstacle's top seen from the frame's position
            x, y, z = (float(v) for v in h[1])
            return math.atan2(ob.top_m - z, max(ob.primitive.footprint_distance(x, y), 1e-6))

        # first detection of THIS obstacle: a frame that triggered while its top stood above the aircraft
        # (an SSA camera only sees tops above its horizon; triggers before that were something else)
        first = next((h for h in hist if h[2] and true_theta_r(h) > 0.0), None)
        win = fw.explain_window_s
        if first is None:
            above = any(true_theta_r(h) > 0.0 for h in hist)
            text += f"; no trigger with its top above the aircraft in the last {win:g} s" + (
                "" if above or not hist else " (it was below the aircraft: flown down onto it)"
            )
        elif math.isfinite(first[4]):
            geo = true_theta_r(first)
            text += (f"; first trigger {t - first[0]:.1f} s before: true theta_r {math.degrees(geo):.1f} deg vs "
                     f"theta_max {math.degrees(first[4]):.1f} deg")  # fmt: skip
            # for the reader: the steepest flight path the autopilot flies (its climb-rate clip at that
            # airspeed); to clear a top the flight path, not the pitch, must exceed theta_r
            alt = getattr(getattr(getattr(self.vehicle, "params", None), "autopilot", None), "altitude", None)
            if alt is not None and first[5] > 0.0:
                gam = math.asin(min(1.0, alt.climb_max_mps / first[5]))
                text += f", autopilot climb angle {math.degrees(gam):.1f} deg"
            if geo > first[4]:
                rec.event(t, "crash_explained_geometric", first[1], obstacle)
        return text + ")"

    def _command(self, ascend: bool, est, cruise: float) -> NavCommand:
        target = self.mission.target_enu()
        if self.rc_policy is None:
            return NavCommand(target, cruise, None)
        from ssa_sim.ssa.policy import Decision

        decision = Decision(ascend, ascend, "ascend" if ascend else "clear")
        return self.rc_policy.nav_command(decision, target, float(est.position_enu_m[2]), cruise)

    def _respawn(self, state: VehicleState, rec: Recorder, t: float) -> VehicleState:
        """Put the vehicle `respawn_margin_m` above the highest obstacle within `respawn_clear_radius_m`
        (at least its body radius), and make the height stick."""
        x, y = float(state.position_enu_m[0]), float(state.position_enu_m[1])
        clear_r = max(self.radius_m, self.cfg.crash.respawn_clear_radius_m)
        top = float(self.world.top_height_m(x, y, clear_r))
        z = max(top, 0.0) + self.cfg.crash.respawn_margin_m + self.radius_m
        self.vehicle.teleport(np.array([x, y, z]))
        new = self.vehicle.state
        rec.event(t, "respawn", new.position_enu_m, f"{z:.1f}")
        # The guidance keeps the new height, or it would fly straight back down into the obstacle.
        if self.rc_policy is not None:
            self.rc_policy.hold_height_m = max(self.rc_policy.hold_height_m or -math.inf, z)
        self.mission.raise_height_to(z)
        return new

    def _row(self, t, state: VehicleState, est, cmd: NavCommand | None, det, ascend, refused, adc, theta_r) -> tuple:
        p, v = state.position_enu_m, state.velocity_enu_mps
        ep = est.position_enu_m
        if cmd is not None:
            c = cmd.target_enu_m
            cmd_vals = (float(c[0]), float(c[1]), float(c[2]), float(cmd.speed_mps),
                        NAN if cmd.climb_rate_mps is None else float(cmd.climb_rate_mps))  # fmt: skip
        else:
            cmd_vals = (NAN,) * 5
        if det is not None:
            det_vals = (det.s_all, det.s_b_max, det.uncertainty_sum, theta_r)
            detected = det.above_threshold
        else:
            det_vals = (NAN,) * 4
            detected = False
        x, y = float(p[0]), float(p[1])
        return (
            round(t, 9), x, y, float(p[2]), float(v[0]), float(v[1]), float(v[2]),
            state.roll_rad, state.pitch_rad, state.yaw_rad,
            float(ep[0]), float(ep[1]), float(ep[2]), est.roll_rad, est.pitch_rad, est.yaw_rad,
            *cmd_vals,
            cmd_vals[2] if self.rc_policy is not None else self.mission.height_ref_m,
            self.mission.target_index,
            *det_vals,
            int(ascend), int(detected), int(refused),
            NAN if adc is None else adc[0], NAN if adc is None else adc[1],
            float(self.world.top_height_m(x, y, 0.0)),
        )  # fmt: skip
