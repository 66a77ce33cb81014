"""`ssa.policy: deviate` — the rotorcraft steers around what blocks its path
(paper section 4.1's future work, issue 13).

Each bin is an interval of relative yaw (earth bins: in a plane parallel to the ground; body bins: image
columns), so the filtered bin counts say in which directions something protrudes above the camera's
horizon. A bin is blocked when its count exceeds ssa.deviate.bin_threshold_px (default tau_b_px); a
direction is free when its bin and margin_bins neighbours on either side are free.

Steering, every camera frame: the goal is a point lookahead_m ahead on the active leg (the projection of
the position on the previous-waypoint -> target line, clipped at the target), so that the vehicle rejoins
the A -> B line once clear. If the centre bins are free and the goal's direction is free (or outside the
view), it flies to the goal at cruise speed; otherwise it flies, at deviate_speed_mps, the free direction
in view closest to the goal's direction (ties: the least turn), keeping that heading at least hold_s while
it stays free. No free direction in view: `deviate` hovers and yaws search_turn_deg towards the emptier
side; `ascend_or_deviate` (policies/ascend_or_deviate.py) climbs (the ascend-only rule of policies/ascend.py on the blocking threshold, with
its hold height), and also climbs whenever that rule fires and at least many_fraction of the bins are
blocked ("ascend if there are
obstacles in many different directions and deviate if there are only obstacles in the flight path").

Crossing floor (crossing, off by default: measured, it did not lower the crash count): a top ahead
sinks through the horizon while the vehicle rises, and from then on the camera cannot see it; the fall
of its bin count over the height gained bounds how far above the camera it still is, and the height
floor is raised to clear it by ssa.clearance_m (see `CrossingMemory`).

Thin structures level with the camera (dither_m > 0): in cruise the held height gets a sinusoidal dither
of dither_m over dither_period_s, so a top at camera height rises above the horizon for half a period.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.frames import forward_enu, wrap_pi
from ssa_sim.policies.ascend import CLEAR, Decision, RotorcraftPolicy, RuleHooks
from ssa_sim.policies.base import SSA_EVENTS, AvoidancePolicy, FrameInput, FrameOutcome, PolicyContext
from ssa_sim.state import NavCommand

NAN = math.nan
_NOT_ARMED = Decision(False, CLEAR)

# steering modes
GOAL = "goal"  # flying the leg
DEVIATE = "deviate"  # flying a free heading beside the obstacle
SEARCH = "search"  # nothing free in view: hover and yaw
CLIMB = "climb"  # ascend_or_deviate: the ascend-only rule


class DeviateConfig(StrictModel):
    """Rotorcraft deviation (`ssa.policy: deviate` / `ascend_or_deviate`, this module; issue 13)."""

    # A bin is blocked when its filtered count exceeds this (None: bin_threshold_factor x tau_b_px). Far
    # away, the campus's skyline puts 15-30 px in every bin at 10-80 m of height (ascend-only climbs on it
    # to ~80 m at A); only a near obstacle fills a bin beyond ~3 x tau_b (a 3.5 m chimney 30 m above the
    # camera gives ~70 px at 100 m).
    bin_threshold_px: float | None = Field(None, gt=0.0)
    bin_threshold_factor: float = Field(3.0, gt=0.0)
    # A direction is free when its bin and this many bins on either side are free (room for the body).
    margin_bins: int = Field(1, ge=0)
    # ascend_or_deviate climbs instead of deviating when at least this fraction of the bins is blocked
    # ("obstacles in many directions") or no free direction is left in view; its climb rule (policies/ascend.py)
    # runs on the blocking threshold (centre bins) and on S_all > many_fraction x B x that threshold.
    many_fraction: float = Field(0.6, gt=0.0, le=1.0)
    # Horizontal speed while flying a deviation heading (slower: more frames per metre to react).
    deviate_speed_mps: float = Field(4.0, gt=0.0)
    # The steering target is this far ahead along the chosen heading (deviating) or along the leg.
    lookahead_m: float = Field(40.0, gt=0.0)
    # A chosen deviation heading is kept at least this long while its direction stays free (no chatter as
    # the view turns with the yaw).
    hold_s: float = Field(1.5, ge=0.0)
    # No free direction (pure deviate): hover and yaw this far towards the emptier side, then look again.
    search_turn_deg: float = Field(45.0, gt=0.0, le=180.0)
    # A deviation flies over ground the camera never saw from above, where a roof level with the camera
    # is invisible (below its horizon): on entering one, the height floor becomes the commanded reference
    # plus this, kept until a star forces the height down (docs/avoidance.md, "Height floor on deviations").
    rise_m: float = Field(3.0, ge=0.0)
    # Thin-structure cue: a periodic height dither of this amplitude (m) and period (s) in cruise, so that
    # a top level with the camera rises above its horizon for part of each period; 0 = off.
    dither_m: float = Field(0.0, ge=0.0)
    dither_period_s: float = Field(4.0, gt=0.0)
    # Crossing floor (docs/avoidance.md, "Crossing floor"): while the vehicle rises, a top ahead sinks
    # towards the horizon and its bin count shrinks linearly with the height gained (vertical parallax),
    # so a count that fell by dc over a rise dz bounds the top's height above the camera by dz c / dc.
    # A top found within crossing_band_m of the camera gets the height floor raised to clear it by
    # ssa.clearance_m, as a climb clears the obstacle it climbed. Counts are compared between frames of
    # the last crossing_window_s whose heading agrees within half a centre bin and which lie at least
    # crossing_rise_m lower; a fall smaller than crossing_min_drop_px (None: ssa.tau_b_px) is noise.
    # Off by default: measured on the 10-seed table it did not lower the crash count (docs/avoidance.md,
    # "Results after the crossing floor"); the floors it picks can sit in another top's band.
    crossing: bool = False
    crossing_rise_m: float = Field(1.0, gt=0.0)
    crossing_window_s: float = Field(3.0, gt=0.0, le=30.0)
    crossing_band_m: float = Field(4.0, gt=0.0)
    crossing_min_drop_px: float | None = Field(None, gt=0.0)

    @property
    def search_turn_rad(self) -> float:
        return math.radians(self.search_turn_deg)


def bin_yaws_rad(camera, n_bins: int) -> np.ndarray:
    """(B,) relative yaw of each bin's centre, positive to the right (heading is clockwise from north):
    bins are W/B px of horizon each, centred on the image centre, so the centre of bin b lies
    (b + 0.5 - B/2) W/B px from it, i.e. at atan(offset / fx)."""
    offset = (np.arange(n_bins) + 0.5 - 0.5 * n_bins) * (camera.width / n_bins)
    return np.arctan2(offset, camera.fx)


def free_directions(blocked: np.ndarray, margin: int) -> np.ndarray:
    """(B,) bool: bin b is free and so are margin bins on either side (bins beyond the image count as
    free: what the camera cannot see there is judged when the vehicle turns towards it)."""
    n = blocked.size
    free = ~blocked
    out = free.copy()
    for k in range(1, margin + 1):
        out[k:] &= free[:-k] if k < n else True
        out[:-k] &= free[k:] if k < n else True
    return out


def choose_bin(free: np.ndarray, yaws: np.ndarray, goal_rel_rad: float) -> int | None:
    """The free bin closest to the goal's direction; ties go to the least turn. None if nothing is free."""
    idx = np.flatnonzero(free)
    if idx.size == 0:
        return None
    cost = np.abs(yaws[idx] - goal_rel_rad) + 1e-3 * np.abs(yaws[idx])
    return int(idx[int(np.argmin(cost))])


class CrossingMemory:
    """Tops that sink towards the horizon while the vehicle rises (ssa.deviate.crossing).

    A top h above the camera at distance d fills ~f h / d rows of its bin, so while the vehicle rises by
    dz (and moves little) its count c falls linearly: c_old - c_now = f dz / d x (bin width covered). A
    fall dc therefore bounds the top's height above the camera now by h <= dz c_now / dc (the bound
    holds with a far background in the same bin, which only adds to c_now). Frames are compared only
    when their headings agree within `yaw_tol_rad`, so that bin b looks the same way in both.

    `update` returns the highest such bound within `band_m` over the bins (None when there is none). In
    the linear part the bound on the top's height, z + h, is the top plus the background over the slope
    (b / k), whatever the frame; it is taken once, and the frames it came from are then forgotten."""

    def __init__(self, n_bins: int, window_s: float, dt_s: float, rise_m: float, band_m: float,
                 min_drop_px: float, yaw_tol_rad: float):  # fmt: skip
        n = max(2, int(math.ceil(window_s / max(dt_s, 1e-6))) + 1)
        self.window_s, self.rise_m, self.band_m = window_s, rise_m, band_m
        self.min_drop_px, self.yaw_tol_rad = min_drop_px, yaw_tol_rad
        self._t = np.full(n, -math.inf)
        self._z = np.zeros(n)
        self._yaw = np.zeros(n)
        self._c = np.zeros((n, n_bins))
        self._i = 0

    def clear(self) -> None:
        self._t[:] = -math.inf

    def update(self, t_s: float, z_m: float, yaw_rad: float, counts: np.ndarray) -> float | None:
        c = np.asarray(counts, dtype=float)
        ok = (t_s - self._t <= self.window_s) & (z_m - self._z >= self.rise_m)
        ok &= np.abs(wrap_pi(self._yaw - yaw_rad)) <= self.yaw_tol_rad
        out = None
        if ok.any():
            drop = self._c[ok] - c  # (k, B): how much each bin fell since each older, lower frame
            dz = (z_m - self._z[ok])[:, None]
            fell = drop >= self.min_drop_px
            if fell.any():
                h = np.where(fell, dz * c / np.maximum(drop, 1e-9), math.inf).min(axis=0)  # tightest, per bin
                near = h <= self.band_m
                if near.any():
                    out = float(h[near].max())
                    # once reported, forget the frames below: compared with frames above the top, whose
                    # counts no longer fall, they would give a bound that grows with every metre risen
                    self.clear()
        i = self._i
        self._t[i], self._z[i], self._yaw[i], self._c[i] = t_s, z_m, yaw_rad, c
        self._i = (i + 1) % self._t.size
        return out


class DeviatePolicy(RuleHooks, AvoidancePolicy):
    """Steer around obstacles at the mission's height (never climbs)."""

    name = "deviate"
    event_kinds = (*SSA_EVENTS, "deviate_start", "deviate_search", "deviate_stop", "crossing_floor")
    climbs = False

    def __init__(self, ctx: PolicyContext):
        super().__init__(ctx)
        cfg = ctx.cfg.ssa
        self.dcfg = d = cfg.deviate
        self.threshold = (
            d.bin_threshold_px if d.bin_threshold_px is not None else d.bin_threshold_factor * cfg.tau_b_px
        )
        # the climb rule on the blocking threshold: near obstacles, not the far skyline
        rule_cfg = cfg.model_copy(
            update={"tau_b_px": self.threshold, "tau_all_px": d.many_fraction * cfg.n_bins * self.threshold}
        )
        self.rule = RotorcraftPolicy(rule_cfg)
        self._decision = _NOT_ARMED
        self.n_bins = cfg.n_bins
        self.yaws = bin_yaws_rad(ctx.cfg.camera.ssa_model(), cfg.n_bins)
        self.half_fov = float(np.max(np.abs(self.yaws)))
        self.centre = np.array(cfg.centre_bins_resolved, dtype=int)
        self.mode = GOAL
        self._heading = NAN  # the committed world heading of a deviation or search turn
        self._since_s = -math.inf
        self._time_s = 0.0
        self.deviations = 0
        self.searches = 0
        self.climb_decisions = 0
        self._path_m = 0.0
        self.floor_m = -math.inf  # height floor of deviations (ssa.deviate.rise_m), until a star
        self._ref_z = NAN  # the last commanded height before that floor
        self.crossing_floors = 0
        self.crossing_floor_m = -math.inf  # height floor over tops a rise took below the horizon
        self._lift_m = 0.0  # commanded height (without the crossing floor) minus the estimate
        self._rise_until_s = -math.inf  # the crossing rule listens until then
        self.crossings = None
        if d.crossing:
            spacing = float(np.min(np.diff(self.yaws))) if cfg.n_bins > 1 else 2.0 * math.pi
            self.crossings = CrossingMemory(
                cfg.n_bins,
                d.crossing_window_s,
                ctx.camera_dt_s,
                d.crossing_rise_m,
                d.crossing_band_m,
                d.crossing_min_drop_px if d.crossing_min_drop_px is not None else cfg.tau_b_px,
                0.5 * spacing,
            )

    @classmethod
    def fits(cls, vehicle, ssa_cfg) -> str | None:
        if vehicle.min_speed_mps > ssa_cfg.slow_speed_mps:
            return (f"it hovers and yaws in place to look around (its minimum speed is "
                    f"{vehicle.min_speed_mps:g} m/s)")  # fmt: skip
        return None

    @property
    def command_each_tick(self) -> bool:  # a climb follows the estimated height every tick
        return self.mode == CLIMB

    # ---- geometry ----------------------------------------------------------------------------------
    def goal_xy(self, pos_xy: np.ndarray) -> np.ndarray:
        """The point lookahead_m ahead of the position's projection on the active leg (clipped at the
        target): flying to it rejoins the line between the waypoints."""
        m = self.ctx.mission
        i = min(m.target_index, m.n_waypoints - 1)
        b = m.xy[i]
        if i == 0:
            return b.copy()
        a = m.xy[i - 1]
        leg = b - a
        length = float(np.hypot(*leg))
        if length < 1e-6:
            return b.copy()
        u = leg / length
        s = float(np.dot(pos_xy - a, u)) + self.dcfg.lookahead_m
        return b.copy() if s >= length else a + max(s, 0.0) * u

    def _steer(self, frame: FrameInput, det) -> tuple[str, float]:
        """(mode, world heading) for this frame; heading NaN = fly to the goal."""
        est, t = frame.est, frame.time_s
        yaw = float(est.yaw_rad)
        pos = np.asarray(est.position_enu_m, dtype=float)[:2]
        g = self.goal_xy(pos) - pos
        goal_rel = float(wrap_pi(math.atan2(g[0], g[1]) - yaw))
        blocked = np.asarray(det.bins) > self.threshold
        free = free_directions(blocked, self.dcfg.margin_bins)
        centre_free = not blocked[self.centre].any()
        # the goal's bin; outside the view, the outermost bin on its side (turning towards it shows more)
        goal_bin = int(np.argmin(np.abs(self.yaws - goal_rel)))
        self._blocked_fraction = float(blocked.mean())
        self._no_free = not free.any()
        if centre_free and free[goal_bin]:
            return GOAL, NAN
        # a committed heading is kept while it is young and its direction still free in view
        if self.mode in (DEVIATE, SEARCH) and t - self._since_s < self.dcfg.hold_s:
            rel = float(wrap_pi(self._heading - yaw))
            if abs(rel) > self.half_fov or free[int(np.argmin(np.abs(self.yaws - rel)))]:
                return self.mode, self._heading
        b = choose_bin(free, self.yaws, goal_rel)
        if b is None:
            left, right = (
                float(np.sum(det.bins[: self.n_bins // 2])),
                float(np.sum(det.bins[self.n_bins // 2 :])),
            )
            side = -1.0 if left < right else 1.0
            return SEARCH, float(wrap_pi(yaw + side * self.dcfg.search_turn_rad))
        return DEVIATE, float(wrap_pi(yaw + self.yaws[b]))

    def _near(self, det):
        """The detection with its threshold flags re-taken on the blocking threshold (the detector's own
        flags use tau_b / tau_all, which the far skyline exceeds)."""
        rc = self.rule.cfg
        above_all = det.s_all > rc.tau_all_px
        above_centre = det.s_b_max > rc.tau_b_px
        return dataclasses.replace(det, above_all=bool(above_all), above_centre=bool(above_centre),
                                   above_threshold=bool(above_all or above_centre))  # fmt: skip

    # ---- hooks -------------------------------------------------------------------------------------
    def _arbitrate(self, frame: FrameInput, d: Decision, mode: str) -> str:
        """pure deviation: the steering mode as it is."""
        return mode

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        det = frame.detection
        self._time_s = frame.time_s
        theta_r = det.theta_r_centre_rad if det.theta_r_centre_rad is not None else NAN
        if not frame.armed:
            self._decision, self.mode = _NOT_ARMED, GOAL
            return FrameOutcome(theta_r_rad=theta_r)
        d = self.rule.decide(self._near(det), frame.est.roll_rad, frame.est.pitch_rad)
        if self.crossings is not None:
            self._crossing_floor(frame, det)
        prev = self.mode
        mode, heading = self._steer(frame, det)
        mode = self._arbitrate(frame, d, mode)
        if mode != prev or (mode in (DEVIATE, SEARCH) and heading != self._heading):
            self._since_s = frame.time_s
        if mode in (DEVIATE, SEARCH) and prev not in (DEVIATE, SEARCH):
            ref = self._ref_z if math.isfinite(self._ref_z) else float(frame.est.position_enu_m[2])
            self.floor_m = max(self.floor_m, ref + self.dcfg.rise_m)  # on the reference: no ratchet
        if mode != prev:
            p = frame.state.position_enu_m
            if mode == DEVIATE:
                self.deviations += 1
                self.ctx.emit(
                    frame.time_s,
                    "deviate_start",
                    p,
                    f"{math.degrees(wrap_pi(heading - frame.est.yaw_rad)):.0f} deg",
                )
            elif mode == SEARCH:
                self.searches += 1
                self.ctx.emit(frame.time_s, "deviate_search", p, "")
            elif prev in (DEVIATE, SEARCH) and mode == GOAL:
                self.ctx.emit(frame.time_s, "deviate_stop", p, "")
        self.mode, self._heading = mode, heading
        self._decision = d if mode == CLIMB else Decision(False, CLEAR)
        if mode == CLIMB and prev != CLIMB:
            self.climb_decisions += 1
        return FrameOutcome(mode == CLIMB, d.refused_uncertain, d.gated, theta_r)

    def _crossing_floor(self, frame: FrameInput, det) -> None:
        """Raise the height floor over a top the rise is taking below the horizon (CrossingMemory): the
        camera will not see it again, and the height estimate wanders by ~1 m, so clear it as a climb
        clears its obstacle (reached height + ssa.clearance_m)."""
        z, t = float(frame.est.position_enu_m[2]), frame.time_s
        # Only on a commanded rise (a deviation's floor, the climb rule's hold after a climb) and the
        # window after it: in level flight a "rise" of the estimate is its noise, the camera does not
        # move up. Not on its own floor's rises nor inside a climb (which clears what it climbed by its
        # hold): each would take the next tops below the horizon and climb the skyline step by step.
        if self._lift_m > 0.5 * self.dcfg.crossing_rise_m:
            self._rise_until_s = t + self.dcfg.crossing_window_s
        if self.mode == CLIMB or t > self._rise_until_s:
            self.crossings.clear()
            return
        h = self.crossings.update(frame.time_s, z, float(frame.est.yaw_rad), det.bins)
        if h is None:
            return
        floor = z + h + self.rule.cfg.clearance_m
        if floor > max(self.floor_m, self.crossing_floor_m) + 0.1:  # (no event per frame of one top)
            self.crossing_floor_m = floor
            self.crossing_floors += 1
            self.ctx.emit(frame.time_s, "crossing_floor", frame.state.position_enu_m,
                          f"top <= {h:.1f} m above, floor {floor:.1f}")  # fmt: skip

    def preview(self, frame: FrameInput) -> bool:
        """Whether this frame would make the policy avoid (deviate, search or climb), leaving it as it is."""
        if not frame.armed:
            return False
        twin = copy.copy(self)
        twin.rule = copy.deepcopy(self.rule)
        twin.ctx = copy.copy(self.ctx)
        twin.ctx.emit = lambda *a, **k: None  # noqa: ARG005 - a preview records nothing
        d = twin.rule.decide(self._near(frame.detection), frame.est.roll_rad, frame.est.pitch_rad)
        mode, _ = twin._steer(frame, frame.detection)
        return twin._arbitrate(frame, d, mode) != GOAL

    def command(self, target_enu_m: np.ndarray, est, cruise_speed_mps: float) -> NavCommand:
        pos = np.asarray(est.position_enu_m, dtype=float)
        wp = np.asarray(target_enu_m, dtype=float)
        if self.climbs:
            base = self.rule.nav_command(self._decision, wp, float(pos[2]), cruise_speed_mps)
        else:
            base = NavCommand(wp.copy(), cruise_speed_mps, None)
        z, speed, rate = float(base.target_enu_m[2]), base.speed_mps, base.climb_rate_mps
        if self.mode in (DEVIATE, SEARCH):
            xy = pos[:2] + self.dcfg.lookahead_m * forward_enu(self._heading)[:2]
            speed = min(speed, self.dcfg.deviate_speed_mps if self.mode == DEVIATE else 0.0)
        elif self.mode == CLIMB:
            xy = wp[:2]
        else:
            xy = self.goal_xy(pos[:2])
            if np.hypot(*(wp[:2] - xy)) < 1e-6:
                xy = wp[:2]  # the waypoint itself: the mission reaches it
        self._ref_z = z
        z = max(z, self.floor_m)
        self._lift_m = z - float(pos[2])
        z = max(z, self.crossing_floor_m)
        if rate is None and self.dcfg.dither_m > 0.0:  # thin-structure cue in cruise
            z += self.dcfg.dither_m * math.sin(2.0 * math.pi * self._time_s / self.dcfg.dither_period_s)
        if self.mode == SEARCH:
            # hover: a target 1 m ahead on the search heading turns the nose without advancing (speed 0)
            xy = pos[:2] + 2.0 * forward_enu(self._heading)[:2]
        return NavCommand(np.array([xy[0], xy[1], z]), float(speed), rate)

    def on_waypoint(self, index: int, forced_height: bool) -> None:
        super().on_waypoint(index, forced_height)
        if forced_height:
            self.floor_m = self.crossing_floor_m = -math.inf
            self._rise_until_s = -math.inf
            if self.crossings is not None:
                self.crossings.clear()  # the star's descent is no rise

    def on_respawn(self, height_m: float) -> None:
        super().on_respawn(height_m)
        self.mode = GOAL
        if self.crossings is not None:
            self.crossings.clear()  # the respawn's jump up is no rise seen by the camera

    def summary(self) -> dict:
        return {
            "deviations": self.deviations,
            "deviate_searches": self.searches,
            "climb_decisions": self.climb_decisions,
            "crossing_floors": self.crossing_floors,
        }
