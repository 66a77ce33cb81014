"""A kinematic helicopter: it accelerates by tilting its thrust vector, as a real rotorcraft does.

Per physics step (dt):
1. guidance on `nav` (the estimated state): yaw towards the waypoint first, then advance (speed
   scaled down while the nose is off the bearing, and limited to k_position x distance on arrival);
   height held by a climb-rate command (or NavCommand.climb_rate_mps), clipped to the climb and
   descent limits;
2. velocity control: the horizontal acceleration wanted, a = k_v (v_c - v) + drag feed-forward,
   clipped to g tan(tilt_max), becomes a pitch/roll command (nose down to speed up, nose up to brake);
3. attitude: roll and pitch follow their commands as a first-order lag (attitude_tau_s) with a rate
   limit; yaw rate is a clipped P on the yaw error;
4. physics: the thrust (along -body z) is set so that the vertical acceleration is the commanded one;
   the true acceleration is thrust + gravity + linear drag, so the horizontal motion comes only from
   the actual tilt. Specific force (what accelerometers read) is (thrust + drag) / m in body axes.
The pitch excursions when speeding up and braking are thereby visible to the camera, which is what
makes the paper's no-state-estimate condition climb too much (section 4.2.2).

Wind (`set_wind`, ssa_sim.world.wind): the drag acts on the AIR-relative velocity v - w, w = steady wind +
gust + turbulence (ssa_sim.world.wind.DrydenLite), so the wind drifts the helicopter and the velocity loop
must tilt it into the wind to hold its track. The P velocity loop alone would keep a ground-speed error
of drag / (k_v + drag) x wind (13 %, 0.65 m/s of drift in 5 m/s); in wind the autopilot adds an integral
term (ki_wind_per_s2: the trim tilt that holds the track, as a real rotorcraft autopilot learns it). It is
off in calm air, where the paper-table runs must stay bit-identical. The vertical acceleration is still
exactly the commanded one (the thrust cancels the vertical drag), so turbulence moves it sideways only.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.errors import DivergedError
from ssa_sim.frames import G0, body_rates_from_euler_rates, forward_enu, rot_enu_from_body, wrap_pi
from ssa_sim.rates import steps_in
from ssa_sim.state import NavCommand, VehicleState
from ssa_sim.vehicles.params import HelicopterParams

_MIN_THRUST_UP = 0.2  # thrust-axis up component floor: no infinite thrust when tilted near 90 deg
_MAX_THRUST_G = 2.5  # thrust limit per unit mass, in g
# Velocity-loop integral gain in wind: s^2 + (k_v + drag) s + ki, critically damped-ish (zeta ~1.2) at 0.15
KI_WIND_PER_S2 = 0.15


def _clip(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


class Helicopter:
    """Build with make_vehicle('helicopter', ...)."""

    kind = "helicopter"

    def __init__(self, params: HelicopterParams, seed: int = 0):
        self.params = params
        self.seed = int(seed)  # the wind field carries its own seed (set_wind); kept for the interface
        self._wind = None  # a ssa_sim.world.wind.WindField, or None: calm air (the original code path)
        self._turb = None
        self._i_vel = np.zeros(2)  # velocity-loop integral (m/s^2, ENU), used only in wind
        self.physics_hz = float(params.physics_hz)
        self.dt_physics_s = 1.0 / self.physics_hz
        self.body_radius_m = float(params.body_radius_m)
        self._state: VehicleState | None = None
        self._t0 = 0.0
        self._ticks = 0

    @property
    def state(self) -> VehicleState:
        if self._state is None:
            raise RuntimeError("call reset() first")
        return self._state

    def set_wind(self, wind) -> None:
        """Fly in `wind` (a ssa_sim.world.wind.WindField) from now on; None = calm air."""
        self._wind = wind
        self._turb = None if wind is None else wind.turbulence_model()
        self._i_vel = np.zeros(2)

    def reset(self, initial: VehicleState) -> VehicleState:
        s = initial.copy()
        if self._wind is None:
            s.airspeed_mps = float(np.linalg.norm(s.velocity_enu_mps))
        else:
            s.airspeed_mps = float(np.linalg.norm(s.velocity_enu_mps - self._wind.steady_enu))
        s.alpha_rad = 0.0
        s.specific_force_body_mps2 = self._specific_force(s, np.zeros(3))
        self._t0 = float(initial.time_s)
        self._ticks = 0
        self._state = s
        if self._wind is not None:
            self._i_vel = np.zeros(2)
        return s

    def teleport(self, position_enu: np.ndarray) -> VehicleState:
        """Move to `position_enu` keeping heading and horizontal velocity; vertical motion stopped."""
        s = self.state.copy()
        s.position_enu_m = np.asarray(position_enu, dtype=float).copy()
        s.velocity_enu_mps[2] = 0.0
        s.body_rates_radps[:] = 0.0
        s.airspeed_mps = float(np.linalg.norm(s.velocity_enu_mps))
        s.specific_force_body_mps2 = self._specific_force(s, np.zeros(3))
        self._state = s
        return s

    def initial_state(self, position_enu: np.ndarray, yaw_rad: float, speed_mps: float) -> VehicleState:
        """Flying level at `speed_mps` along the heading."""
        return VehicleState(
            time_s=0.0,
            position_enu_m=np.asarray(position_enu, dtype=float).copy(),
            velocity_enu_mps=float(speed_mps) * forward_enu(yaw_rad),
            yaw_rad=float(yaw_rad),
            airspeed_mps=float(speed_mps),
        )

    @property
    def climb_rate_max_mps(self) -> float:
        return float(self.params.climb_max_mps)

    min_speed_mps = 0.0  # it hovers

    def theta_max_rad(self, alpha_rad: float) -> float:  # noqa: ARG002 - same signature as the fixed wing
        """A rotorcraft can climb vertically: any obstacle can be climbed over."""
        return math.pi / 2

    # ---- stepping ------------------------------------------------------------------------------
    def step(self, cmd: NavCommand, nav, dt_s: float) -> VehicleState:
        n = steps_in(dt_s, self.physics_hz) if dt_s != self.dt_physics_s else 1
        a_c, climb_c, yaw_rate_c = self._guidance(cmd, nav, dt_s)
        self._state = self.state.copy()  # every step returns a new state object, as the fixed wing does
        nav_yaw = float(nav.yaw_rad)
        for _ in range(n):
            self._integrate(a_c, climb_c, yaw_rate_c, nav_yaw, self.dt_physics_s)
        return self._state

    def _guidance(self, cmd: NavCommand, nav, dt_s: float) -> tuple[tuple[float, float], float, float]:
        """(wanted horizontal acceleration ENU, climb-rate command, yaw-rate command) from `nav`."""
        p = self.params
        pos, vel = nav.position_enu_m, nav.velocity_enu_mps
        tgt = cmd.target_enu_m
        dx, dy = float(tgt[0]) - float(pos[0]), float(tgt[1]) - float(pos[1])
        dist = math.hypot(dx, dy)
        yaw = float(nav.yaw_rad)
        if dist > p.arrive_radius_m:
            bearing = math.atan2(dx, dy)
            yaw_err = float(wrap_pi(bearing - yaw))
        else:
            yaw_err = 0.0
        yaw_rate_c = _clip(p.k_yaw_per_s * yaw_err, -p.yaw_rate_max_radps, p.yaw_rate_max_radps)
        gate = _clip(1.0 - abs(yaw_err) / p.yaw_gate_rad, 0.0, 1.0)  # yaw first, then advance
        speed = min(float(cmd.speed_mps), p.k_position_per_s * dist) * gate
        ux, uy = (dx / dist, dy / dist) if dist > 1e-6 else (0.0, 0.0)
        vx, vy = float(vel[0]), float(vel[1])
        a_lim = G0 * math.tan(p.tilt_max_rad)
        ax = p.k_velocity_per_s * (speed * ux - vx) + p.drag_per_s * speed * ux
        ay = p.k_velocity_per_s * (speed * uy - vy) + p.drag_per_s * speed * uy
        if self._wind is not None:  # the integral term that learns the tilt holding the track in wind
            iv = self._i_vel
            iv[0] += KI_WIND_PER_S2 * (speed * ux - vx) * dt_s
            iv[1] += KI_WIND_PER_S2 * (speed * uy - vy) * dt_s
            n_i = float(iv @ iv)
            if n_i > a_lim * a_lim:  # anti-windup: never more than the tilt limit
                iv *= a_lim / math.sqrt(n_i)
            ax, ay = ax + float(iv[0]), ay + float(iv[1])
        a = math.hypot(ax, ay)
        if a > a_lim:
            ax, ay = ax * a_lim / a, ay * a_lim / a
        if cmd.climb_rate_mps is not None:
            climb = float(cmd.climb_rate_mps)
        else:
            climb = p.k_height_per_s * (float(tgt[2]) - float(pos[2]))
        climb_c = _clip(climb, -p.descent_max_mps, p.climb_max_mps)
        az = _clip(
            p.k_climb_per_s * (climb_c - float(vel[2])), -p.vertical_accel_max_mps2, p.vertical_accel_max_mps2
        )
        return (ax, ay), az, yaw_rate_c

    def _integrate(
        self, a_c: tuple[float, float], az_c: float, yaw_rate_c: float, nav_yaw: float, dt: float
    ) -> None:
        p = self.params
        s = self._state
        assert s is not None
        yaw = s.yaw_rad
        # Wanted acceleration in the heading frame the autopilot believes in -> tilt command
        # (nose down = forward acceleration).
        fx, fy = math.sin(nav_yaw), math.cos(nav_yaw)  # forward (ENU)
        a_fwd = a_c[0] * fx + a_c[1] * fy
        a_right = a_c[0] * fy - a_c[1] * fx
        pitch_c = -math.atan2(a_fwd, G0)
        roll_c = math.atan2(a_right * math.cos(pitch_c), G0)
        tilt = p.tilt_max_rad
        pitch_c = _clip(pitch_c, -tilt, tilt)
        roll_c = _clip(roll_c, -tilt, tilt)
        rmax = p.tilt_rate_max_radps
        roll_rate = _clip((roll_c - s.roll_rad) / p.attitude_tau_s, -rmax, rmax)
        pitch_rate = _clip((pitch_c - s.pitch_rad) / p.attitude_tau_s, -rmax, rmax)
        roll = s.roll_rad + roll_rate * dt
        pitch = s.pitch_rad + pitch_rate * dt
        yaw = float(wrap_pi(yaw + yaw_rate_c * dt))

        r_wb = rot_enu_from_body(roll, pitch, yaw)
        v = s.velocity_enu_mps
        w = None if self._wind is None else self._air_velocity(s)
        drag = -p.drag_per_s * v if w is None else -p.drag_per_s * (v - w)
        # Thrust per unit mass along -body z, so that the vertical acceleration is the commanded one.
        up = -r_wb[2, 2]  # ENU z component of the thrust direction (-body z)
        thrust = _clip((G0 + az_c - drag[2]) / max(up, _MIN_THRUST_UP), 0.0, _MAX_THRUST_G * G0)
        acc = -thrust * r_wb[:, 2] + drag
        acc[2] -= G0
        v_new = v + acc * dt
        s.position_enu_m = s.position_enu_m + 0.5 * (v + v_new) * dt
        s.velocity_enu_mps = v_new
        s.roll_rad, s.pitch_rad, s.yaw_rad = roll, pitch, yaw
        s.body_rates_radps = np.array(
            body_rates_from_euler_rates(roll, pitch, roll_rate, pitch_rate, yaw_rate_c)
        )
        # Specific force in body axes: the non-gravitational acceleration, R^T (a - g).
        s.specific_force_body_mps2 = r_wb.T @ (acc + np.array([0.0, 0.0, G0]))
        if w is None:
            s.airspeed_mps = float(math.sqrt(float(v_new @ v_new)))
        else:
            s.airspeed_mps = float(np.linalg.norm(v_new - w))
        self._ticks += 1
        s.time_s = self._t0 + self._ticks * self.dt_physics_s
        if not (math.isfinite(s.position_enu_m.sum()) and math.isfinite(v_new.sum())):
            raise DivergedError(f"helicopter state became non-finite at t = {s.time_s:.3f} s")

    def _air_velocity(self, s: VehicleState) -> np.ndarray:
        """The air's velocity (ENU) at the helicopter on this physics step."""
        w = self._wind.steady_enu + self._wind.next_gust()
        if self._turb is not None:
            w = w + self._turb.step(float(s.position_enu_m[2]), s.airspeed_mps)
        return w

    def _specific_force(self, s: VehicleState, acc: np.ndarray) -> np.ndarray:
        r_wb = rot_enu_from_body(s.roll_rad, s.pitch_rad, s.yaw_rad)
        return r_wb.T @ (acc + np.array([0.0, 0.0, G0]))
