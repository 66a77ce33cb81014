"""A Paparazzi-like fixed-wing autopilot, pure Python floats (it runs every physics tick).

Structure (after Paparazzi's fixed-wing `v_ctl`/`h_ctl` loops in their airspeed mode):
- vertical: height error -> climb-rate command (P, clipped; or the NavCommand's climb_rate_mps);
  climb-rate error -> pitch command (PI + flight-path feed-forward); pitch -> elevator (PD);
- speed: airspeed error -> throttle (PI, plus a climb-rate feed-forward);
- lateral: course error to the waypoint -> bank command (P, clipped at the bank limit);
  bank error -> yaw-rate command -> rudder (the yaw-rate loop damps the dutch roll). With no ailerons the rudder yaws the aircraft and the
  dihedral (Cl_beta) turns the sideslip into bank;
- stall protection: below v_min, or with the estimated angle of attack above alpha_max, the pitch
  command is lowered (down to pitch_recover_rad) and the throttle opened, until speed is back.

Airspeed is the pitot's (`nav.pitot_airspeed_mps`, when the estimate carries one: flying in wind, the
speed loop, the stall protection, the flight-path angle and the turn rate all need the AIR speed);
without a pitot it is |nav velocity| (calm air; the paper's EasyStar had none). The angle of attack is
theta - gamma, gamma = asin(climb rate / airspeed), from the state the autopilot is given.
"""

from __future__ import annotations

import math

from ssa_sim.frames import G0
from ssa_sim.state import NavCommand
from ssa_sim.vehicles.params import FixedWingAutopilotParams
from ssa_sim.vehicles.trim import TrimResult


def _clip(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


class FixedWingAutopilot:
    """compute(cmd, nav, dt) -> (pitch_cmd, yaw_cmd, motor_cmd); holds the integrators."""

    def __init__(self, params: FixedWingAutopilotParams, trim: TrimResult):
        self.p = params
        self.trim = trim
        self.reset()

    def reset(self) -> None:
        self.i_throttle = 0.0
        self.i_pitch = 0.0
        # Last commands, for logs and tests.
        self.climb_rate_cmd_mps = 0.0
        self.pitch_cmd_rad = self.trim.theta_rad
        self.bank_cmd_rad = 0.0
        self.stall_active = False

    def compute(self, cmd: NavCommand, nav, dt: float) -> tuple[float, float, float]:
        p = self.p
        alt, spd, lat, stall = p.altitude, p.airspeed, p.lateral, p.stall
        trim = self.trim
        pos = nav.position_enu_m
        vel = nav.velocity_enu_mps
        rates = nav.body_rates_radps
        x, y, z = float(pos[0]), float(pos[1]), float(pos[2])
        vx, vy, vz = float(vel[0]), float(vel[1]), float(vel[2])
        phi, theta, psi = float(nav.roll_rad), float(nav.pitch_rad), float(nav.yaw_rad)
        pr, qr, rr = float(rates[0]), float(rates[1]), float(rates[2])
        target = cmd.target_enu_m
        tx, ty, tz = float(target[0]), float(target[1]), float(target[2])

        vh2 = vx * vx + vy * vy
        pitot = getattr(nav, "pitot_airspeed_mps", None)
        airspeed = math.sqrt(vh2 + vz * vz) if pitot is None else float(pitot)
        v_safe = airspeed if airspeed > 1.0 else 1.0

        # ---- vertical: height -> climb rate -> pitch ----
        if cmd.climb_rate_mps is not None:
            climb_c = _clip(float(cmd.climb_rate_mps), -alt.descent_max_mps, alt.climb_max_mps)
        else:
            climb_c = _clip(alt.k_climb_per_s * (tz - z), -alt.descent_max_mps, alt.climb_max_mps)
        v_c = float(cmd.speed_mps)
        if v_c < stall.v_min_mps:
            v_c = stall.v_min_mps
        e_climb = climb_c - vz
        cphi = math.cos(phi)
        turn = (1.0 / cphi - 1.0) if cphi > 0.3 else 2.33
        theta_c = (trim.theta_rad * (1.0 + alt.turn_pitch_gain * turn) + math.asin(_clip(climb_c / v_c, -0.9, 0.9))
                   + alt.kp_pitch_per_mps * e_climb + self.i_pitch)  # fmt: skip

        # ---- stall protection ----
        gamma = math.asin(_clip(vz / v_safe, -1.0, 1.0))
        alpha_est = theta - gamma
        short = stall.v_min_mps - airspeed
        over_alpha = alpha_est - stall.alpha_max_rad
        self.stall_active = short > 0.0 or over_alpha > 0.0
        theta_hi = alt.pitch_max_rad
        if self.stall_active:
            lim = trim.theta_rad - stall.pitch_per_mps * max(short, 0.0) - max(over_alpha, 0.0)
            theta_hi = max(min(theta_hi, lim), stall.pitch_recover_rad)
        theta_c = _clip(theta_c, alt.pitch_min_rad, theta_hi)
        # Integrate only while not saturated (anti-windup), and never during a stall recovery.
        if not self.stall_active and alt.pitch_min_rad < theta_c < theta_hi:
            self.i_pitch = _clip(self.i_pitch + alt.ki_pitch_per_m * e_climb * dt, -0.2, 0.2)

        pitch_cmd = trim.pitch_cmd + p.pitch.kp_per_rad * (theta_c - theta) - p.pitch.kd_per_radps * qr
        pitch_cmd = _clip(pitch_cmd, -1.0, 1.0)

        # ---- speed: airspeed -> throttle ----
        e_v = v_c - airspeed
        motor = trim.motor + spd.kp_per_mps * e_v + self.i_throttle + spd.climb_ff_per_mps * climb_c
        if self.stall_active:
            motor = spd.throttle_max
        elif spd.throttle_min < motor < spd.throttle_max:
            self.i_throttle = _clip(self.i_throttle + spd.ki_per_m * e_v * dt, -0.5, 0.5)
        motor = _clip(motor, spd.throttle_min, spd.throttle_max)

        # ---- lateral: course -> bank -> rudder ----
        dx, dy = tx - x, ty - y
        course_c = math.atan2(dx, dy)
        course = math.atan2(vx, vy) if vh2 > 1.0 else psi
        e_course = (course_c - course + math.pi) % (2.0 * math.pi) - math.pi
        if dx * dx + dy * dy < 1.0:  # on top of the waypoint: wings level
            e_course = 0.0
        bank_max = lat.bank_max_rad if not self.stall_active else 0.5 * lat.bank_max_rad
        phi_c = _clip(lat.k_bank_per_rad * e_course, -bank_max, bank_max)
        # Yaw rate of the coordinated turn at the commanded bank (body r = psi_dot cos(phi) cos(theta)).
        r_c = G0 * math.sin(phi_c) / v_safe + lat.k_rate_per_s * (phi_c - phi) - lat.kd_roll * pr
        yaw_cmd = _clip(lat.k_rudder_per_radps * (r_c - rr), -1.0, 1.0)

        self.climb_rate_cmd_mps = climb_c
        self.pitch_cmd_rad = theta_c
        self.bank_cmd_rad = phi_c
        return pitch_cmd, yaw_cmd, motor
