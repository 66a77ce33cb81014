"""The EasyStar-class fixed wing: JSBSim physics + servo/motor lags + the Paparazzi-like autopilot.

step(cmd, nav, dt) runs the autopilot once on `nav` (the estimated state, normally) and then
dt * physics_hz JSBSim steps with those commands (servo and motor lags advanced every step).

Wind (`set_wind`, ssa_sim.world.wind): the steady wind and the seeded gusts are written to JSBSim's
atmosphere (gusts every step), turbulence is JSBSim's own Milspec Dryden model, seeded per run. With a
wind the initial and respawn states keep their AIRSPEED (the ground velocity is air + wind).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from ssa_sim.frames import forward_enu
from ssa_sim.rates import steps_in
from ssa_sim.state import NavCommand, VehicleState
from ssa_sim.vehicles.easystar_model import RHO_SEA_LEVEL, AircraftModel, load_aircraft_model
from ssa_sim.vehicles.fw_autopilot import FixedWingAutopilot
from ssa_sim.vehicles.jsbsim_fdm import JsbsimFdm
from ssa_sim.vehicles.params import FixedWingParams, aircraft_xml_path
from ssa_sim.vehicles.trim import TrimResult, trim

log = logging.getLogger(__name__)


def _lag_coeff(dt: float, tau: float) -> float:
    """Exact discrete first-order lag: y += a (u - y)."""
    return 1.0 if tau <= 0.0 else 1.0 - math.exp(-dt / tau)


RESPAWN_STALL_MARGIN_MPS = 1.0  # a respawned aircraft starts at least this far above its stall speed
RESPAWN_MAX_TRIM_FACTOR = 1.3  # ... and at most this multiple of its trim speed


class FixedWing:
    """JSBSim EasyStar with its autopilot. Build with make_vehicle('fixed_wing', ...)."""

    kind = "fixed_wing"

    def __init__(self, params: FixedWingParams, params_file: str | Path, seed: int = 0):
        self.params = params
        self.seed = int(seed)  # the wind field carries its own seed (set_wind); kept for the interface
        self._wind = None  # a ssa_sim.world.wind.WindField, or None: calm air, JSBSim's wind never touched
        xml = aircraft_xml_path(params, Path(params_file))
        self.model: AircraftModel = load_aircraft_model(xml)
        self.physics_hz = float(params.physics_hz)
        self.dt_physics_s = 1.0 / self.physics_hz
        self.body_radius_m = float(params.body_radius_m)
        self._xml = xml
        self.fdm = JsbsimFdm(xml, self.dt_physics_s, params.origin)
        self.trim_result: TrimResult = trim(self.fdm, params.trim_airspeed_mps)
        self._turbulence_flown = False  # JSBSim's Dryden filters keep their state across run_ic
        log.debug("trim at %.1f m/s: %s", params.trim_airspeed_mps, self.trim_result)
        self.autopilot = FixedWingAutopilot(params.autopilot, self.trim_result)
        act = params.autopilot.actuators
        self._a_servo = _lag_coeff(self.dt_physics_s, act.servo_tau_s)
        self._a_motor = _lag_coeff(self.dt_physics_s, act.motor_tau_s)
        self._state: VehicleState | None = None
        self._t0 = 0.0
        self._ticks = 0
        self._act = [0.0, 0.0, 0.0]

    # ---- the common interface ----------------------------------------------------------------------
    @property
    def state(self) -> VehicleState:
        if self._state is None:
            raise RuntimeError("call reset() first")
        return self._state

    def reset(self, initial: VehicleState) -> VehicleState:
        """Place the aircraft at `initial` (position, ENU velocity, attitude, body rates), controls at trim.

        The angle of attack follows from velocity and attitude (calm air): a start with pitch 0 flies
        at alpha = 0 and settles within a few seconds; `trimmed_state` gives an exactly trimmed start.
        """
        self.autopilot.reset()
        tr = self.trim_result
        self._act = [tr.pitch_cmd, 0.0, tr.motor]
        self.fdm.set_controls(*self._act)
        w = self._wind
        if w is None:
            self.fdm.initialise(initial.position_enu_m, initial.velocity_enu_mps, initial.roll_rad,
                                initial.pitch_rad, initial.yaw_rad, initial.body_rates_radps)  # fmt: skip
        else:
            air = w.steady_enu + w.gust_enu
            self.fdm.initialise(initial.position_enu_m, initial.velocity_enu_mps + air, initial.roll_rad,
                                initial.pitch_rad, initial.yaw_rad, initial.body_rates_radps, air)  # fmt: skip
            self.fdm.set_wind(w.steady_enu)  # run_ic left steady + gust in the steady wind: split them
            self.fdm.set_gust(w.gust_enu)  # JSBSim never clears its gust channel: always write it
        self._t0 = float(initial.time_s)
        self._ticks = 0
        self._state = self.fdm.read_state(self._t0)
        return self._state

    def step(self, cmd: NavCommand, nav, dt_s: float) -> VehicleState:
        """Autopilot on `nav`, then dt_s of physics. Returns (and stores) the new true state."""
        n = steps_in(dt_s, self.physics_hz) if dt_s != self.dt_physics_s else 1
        pitch_c, yaw_c, motor_c = self.autopilot.compute(cmd, nav, dt_s)
        act = self._act
        a_s, a_m = self._a_servo, self._a_motor
        fdm = self.fdm
        gusts = self._wind if self._wind is not None and self._wind.has_gusts else None
        for _ in range(n):
            act[0] += a_s * (pitch_c - act[0])
            act[1] += a_s * (yaw_c - act[1])
            act[2] += a_m * (motor_c - act[2])
            fdm.set_controls(act[0], act[1], act[2])
            if gusts is not None:
                fdm.set_gust(gusts.next_gust())
            fdm.run()
        self._ticks += n
        self._state = fdm.read_state(self._t0 + self._ticks * self.dt_physics_s)
        return self._state

    def set_wind(self, wind) -> None:
        """Fly in `wind` (a ssa_sim.world.wind.WindField) from the next reset on; None = calm air."""
        from ssa_sim.world.wind import JSBSIM_SEVERITY, W20_MPS

        if wind is None and self._wind is None:
            return  # calm stays calm: JSBSim's atmosphere is left exactly as loaded
        if self._turbulence_flown:
            # A fresh FDM (trimmed as in __init__), so that the same seed flies the same turbulence again.
            self.fdm = JsbsimFdm(self._xml, self.dt_physics_s, self.params.origin)
            self.trim_result = trim(self.fdm, self.params.trim_airspeed_mps)
            self._turbulence_flown = False
        self._wind = wind
        if wind is None:
            self.fdm.set_wind(np.zeros(3))
            self.fdm.set_gust(np.zeros(3))
            self.fdm.set_turbulence(0.0, 0, 1)
            return
        lvl = wind.turbulence
        self.fdm.set_turbulence(W20_MPS[lvl], JSBSIM_SEVERITY[lvl], wind.jsbsim_seed())
        self._turbulence_flown = lvl != "none"

    def teleport(self, position_enu: np.ndarray) -> VehicleState:
        """Put the aircraft at `position_enu` after a crash: same heading, wings level, trimmed attitude.

        The ground speed is kept, clipped to [v_min + 1, 1.3 x trim speed] (a crashed aircraft's speed is
        not a sane start), along the current heading; autopilot integrators are cleared.
        """
        s = self.state
        stall = self.params.autopilot.stall
        # in wind the airspeed is what must be sane (the ground speed is airspeed + wind)
        speed = float(np.linalg.norm(s.velocity_enu_mps)) if self._wind is None else float(s.airspeed_mps)
        speed = min(
            max(speed, stall.v_min_mps + RESPAWN_STALL_MARGIN_MPS),
            RESPAWN_MAX_TRIM_FACTOR * self.params.trim_airspeed_mps,
        )
        new = self.trimmed_state(position_enu, s.yaw_rad, speed)
        new.time_s = s.time_s  # time goes on: reset() restarts the tick count from here
        return self.reset(new)

    def initial_state(self, position_enu: np.ndarray, yaw_rad: float, speed_mps: float) -> VehicleState:
        """Trimmed level flight at `speed_mps` (rather than alpha = 0, which would sink and settle)."""
        return self.trimmed_state(position_enu, float(yaw_rad), float(speed_mps))

    @property
    def climb_rate_max_mps(self) -> float:
        return float(self.params.autopilot.altitude.climb_max_mps)

    @property
    def min_speed_mps(self) -> float:  # the stall protection's floor
        return float(self.params.autopilot.stall.v_min_mps)

    def theta_max_rad(self, alpha_rad: float) -> float:
        """Pitch the aircraft can hold in a steady full-throttle climb at `alpha_rad`, capped by the
        autopilot's pitch limit (the avoidance logic cannot get more than the autopilot will command)."""
        rho = RHO_SEA_LEVEL * math.exp(-self.params.origin.alt_msl_m / 8500.0)
        return min(
            self.model.theta_max_rad(float(alpha_rad), rho), self.params.autopilot.altitude.pitch_max_rad
        )

    # ---- helpers -------------------------------------------------------------------------------------
    def trimmed_state(
        self, position_enu: np.ndarray, yaw_rad: float, airspeed_mps: float | None = None
    ) -> VehicleState:
        """Level, wings-level state at `airspeed_mps` (default: the trim speed) with the trim pitch."""
        v = self.params.trim_airspeed_mps if airspeed_mps is None else float(airspeed_mps)
        alpha = self.trim_result.alpha_rad if airspeed_mps is None else self._alpha_for(v)
        return VehicleState(
            position_enu_m=np.asarray(position_enu, dtype=float).copy(),
            velocity_enu_mps=v * forward_enu(yaw_rad),
            pitch_rad=alpha,
            yaw_rad=float(yaw_rad),
            airspeed_mps=v,
            alpha_rad=alpha,
        )

    def _alpha_for(self, v: float) -> float:
        """Angle of attack of level flight at v (lift = weight, thrust's share ignored)."""
        m = self.model
        cl_needed = 2.0 * m.weight_n / (RHO_SEA_LEVEL * v * v * m.wing_area_m2)
        a = m.cl_alpha.x[: int(np.argmax(m.cl_alpha.y)) + 1]
        c = m.cl_alpha.y[: len(a)]
        return float(np.interp(cl_needed, c, a))
