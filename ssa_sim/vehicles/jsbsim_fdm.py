"""The JSBSim adapter: the only place where feet, lbf, slugs, NED and geodetic coordinates appear.

JsbsimFdm loads an aircraft file, places it (ENU position/velocity, attitude, body rates -> JSBSim
initial conditions), runs it, and reads the state back into SI/ENU. Property nodes are looked up once
and cached (`FGPropertyNode.get_double_value` is ~0.1 us, against ~0.15 us for `fdm[name]`).
JSBSim's `False` returns become SimulationError; a non-finite state becomes DivergedError.

ENU from geodetic: a local flat-earth map about the origin (meridian and prime-vertical radii of the
WGS84 ellipsoid at the origin's latitude); height is altitude above sea level minus the origin's.
Over the few kilometres of a run the map error is below a millimetre horizontally, and the ground of
the world is the surface h = origin altitude, as the aircraft's gravity sees it.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import jsbsim
import numpy as np

from ssa_sim.errors import ConfigError, DivergedError, SimulationError
from ssa_sim.frames import FT_TO_M, LBF_TO_N, M_TO_FT, SLUG_TO_KG, enu_to_ned, rot_ned_from_body
from ssa_sim.state import VehicleState
from ssa_sim.vehicles import jsbsim_props as P
from ssa_sim.vehicles.params import GeoOrigin

log = logging.getLogger(__name__)

_WGS84_A = 6378137.0
_WGS84_E2 = 6.69437999014e-3
# Beyond these the model is meaningless for a 0.7 kg foam aircraft: call it diverged.
_MAX_AIRSPEED_MPS = 150.0
_MAX_RATE_RADPS = 60.0


class _LogBridge(jsbsim.FGLogger):
    """Routes JSBSim's console output to Python logging (JSBSim chatters at INFO: we log it at DEBUG)."""

    _LEVELS = {
        jsbsim.LogLevel.WARN: logging.WARNING,
        jsbsim.LogLevel.ERROR: logging.ERROR,
        jsbsim.LogLevel.FATAL: logging.ERROR,
    }

    def __init__(self) -> None:
        super().__init__()
        self._level = logging.DEBUG
        self._parts: list[str] = []

    def set_level(self, level) -> None:  # noqa: ANN001 - jsbsim.LogLevel
        self._level = self._LEVELS.get(level, logging.DEBUG)
        self._parts = []

    def file_location(self, filename: str, line: int) -> None:
        self._parts.append(f"{filename}:{line}: ")

    def message(self, message: str) -> None:
        self._parts.append(message)

    def format(self, format) -> None:  # noqa: A002, ANN001 - colours are ignored
        pass

    def flush(self) -> None:
        text = "".join(self._parts).strip()
        self._parts = []
        if text:
            log.log(self._level, "jsbsim: %s", text)


_bridge: _LogBridge | None = None


def _install_log_bridge() -> None:
    global _bridge
    if _bridge is None:
        _bridge = _LogBridge()
    jsbsim.set_logger(_bridge)  # thread-local in JSBSim: set it in every thread that builds an FDM


class JsbsimFdm:
    """One JSBSim instance of the aircraft at `xml_path`, stepped at `dt_s`.

    xml_path must be <aircraft dir>/<name>/<name>.xml. Controls are normalised: pitch (+ nose up) and
    yaw (+ nose right) in [-1, 1], motor in [0, 1].
    """

    def __init__(self, xml_path: str | Path, dt_s: float, origin: GeoOrigin):
        xml = Path(xml_path).resolve()
        if not xml.is_file():
            raise ConfigError(xml, None, "aircraft file not found")
        _install_log_bridge()
        fdm = jsbsim.FGFDMExec(None)
        fdm.set_debug_level(0)
        adir = str(xml.parent.parent)
        try:
            ok = fdm.load_model_with_paths(xml.stem, adir, adir, adir, True)
        except jsbsim.BaseError as exc:
            raise ConfigError(xml, None, f"JSBSim could not load the aircraft: {str(exc).strip()}") from None
        if not ok:
            raise ConfigError(xml, None, "JSBSim could not load the aircraft (see the log)")
        fdm.set_dt(dt_s)
        self.fdm = fdm
        self.xml_path = xml
        self.dt_s = float(dt_s)
        pm = fdm.get_property_manager()

        def node(name: str):
            n = pm.get_node(name)
            if n is None:
                raise ConfigError(xml, name, "JSBSim property missing (the aircraft file must define it)")
            return n

        self._node = node
        self._state_nodes = tuple(node(n) for n in P.STATE_PROPS)
        self._get = tuple(n.get_double_value for n in self._state_nodes)
        pitch, yaw, motor = (node(n) for n in P.CONTROL_PROPS)
        self._set_pitch, self._set_yaw, self._set_motor = (
            pitch.set_double_value,
            yaw.set_double_value,
            motor.set_double_value,
        )
        self._acc_get = tuple(node(n).get_double_value for n in (
            P.UDOT_FPS2, P.VDOT_FPS2, P.WDOT_FPS2, P.PDOT_RADPS2, P.QDOT_RADPS2, P.RDOT_RADPS2))  # fmt: skip
        self._run = fdm.run
        self._gust_set = tuple(
            node(n).set_double_value for n in (P.GUST_NORTH_FPS, P.GUST_EAST_FPS, P.GUST_DOWN_FPS)
        )
        self.mass_kg = float(fdm[P.MASS_SLUGS]) * SLUG_TO_KG
        self._inv_mass_lbf = LBF_TO_N / self.mass_kg

        self.lat0 = origin.lat_rad
        self.lon0 = origin.lon_rad
        self.alt0_m = origin.alt_msl_m
        s = math.sin(self.lat0)
        den = 1.0 - _WGS84_E2 * s * s
        self._m_per_rad_north = _WGS84_A * (1.0 - _WGS84_E2) / den**1.5
        self._m_per_rad_east = _WGS84_A / math.sqrt(den) * math.cos(self.lat0)

    # ---- controls ------------------------------------------------------------------------------
    def set_controls(self, pitch_norm: float, yaw_norm: float, motor_norm: float) -> None:
        self._set_pitch(pitch_norm)
        self._set_yaw(yaw_norm)
        self._set_motor(motor_norm)

    # ---- placing the aircraft --------------------------------------------------------------------
    def initialise(
        self,
        position_enu_m: np.ndarray,
        velocity_enu_mps: np.ndarray,
        roll_rad: float,
        pitch_rad: float,
        yaw_rad: float,
        body_rates_radps: np.ndarray | None = None,
        wind_enu_mps: np.ndarray | None = None,
    ) -> None:
        """Set JSBSim's initial conditions to this state. `velocity_enu_mps` is the GROUND velocity; with
        `wind_enu_mps` (the air's horizontal velocity) JSBSim starts in that wind (run_ic resets the
        atmosphere's wind to the initial conditions' one), else in calm air (airspeed = ground velocity)."""
        fdm = self.fdm
        pos = np.asarray(position_enu_m, dtype=float)
        v_body = rot_ned_from_body(roll_rad, pitch_rad, yaw_rad).T @ enu_to_ned(velocity_enu_mps)
        rates = np.zeros(3) if body_rates_radps is None else np.asarray(body_rates_radps, dtype=float)
        fdm[P.IC_LAT_GEOD_RAD] = self.lat0 + float(pos[1]) / self._m_per_rad_north
        fdm[P.IC_LON_RAD] = self.lon0 + float(pos[0]) / self._m_per_rad_east
        fdm[P.IC_H_SL_FT] = (self.alt0_m + float(pos[2])) * M_TO_FT
        fdm[P.IC_PHI_RAD] = float(roll_rad)
        fdm[P.IC_THETA_RAD] = float(pitch_rad)
        fdm[P.IC_PSI_RAD] = float(yaw_rad) % (2.0 * math.pi)
        fdm[P.IC_U_FPS] = float(v_body[0]) * M_TO_FT
        fdm[P.IC_V_FPS] = float(v_body[1]) * M_TO_FT
        fdm[P.IC_W_FPS] = float(v_body[2]) * M_TO_FT
        fdm[P.IC_P_RADPS] = float(rates[0])
        fdm[P.IC_Q_RADPS] = float(rates[1])
        fdm[P.IC_R_RADPS] = float(rates[2])
        if wind_enu_mps is not None:
            we, wn = float(wind_enu_mps[0]), float(wind_enu_mps[1])
            # magnitude first: JSBSim turns the stored wind vector to the new direction (a zero one stays zero)
            fdm[P.IC_WIND_MAG_FPS] = math.hypot(we, wn) * M_TO_FT
            fdm[P.IC_WIND_DIR_DEG] = math.degrees(math.atan2(we, wn)) % 360.0
        try:
            ok = fdm.run_ic()
        except jsbsim.BaseError as exc:
            raise SimulationError(f"JSBSim refused the initial conditions: {str(exc).strip()}") from None
        if not ok:
            raise SimulationError("JSBSim refused the initial conditions (run_ic returned False)")

    # ---- wind and turbulence (never called in calm air) -------------------------------------------
    def set_wind(self, steady_enu_mps: np.ndarray) -> None:
        """The steady wind (air velocity, ENU m/s)."""
        fdm = self.fdm
        fdm[P.WIND_NORTH_FPS] = float(steady_enu_mps[1]) * M_TO_FT
        fdm[P.WIND_EAST_FPS] = float(steady_enu_mps[0]) * M_TO_FT
        fdm[P.WIND_DOWN_FPS] = -float(steady_enu_mps[2]) * M_TO_FT

    def set_gust(self, gust_enu_mps: np.ndarray) -> None:
        """The gust on top of the steady wind (ENU m/s), set every step when there are gusts."""
        sn, se, sd = self._gust_set
        sn(float(gust_enu_mps[1]) * M_TO_FT)
        se(float(gust_enu_mps[0]) * M_TO_FT)
        sd(-float(gust_enu_mps[2]) * M_TO_FT)

    def set_turbulence(self, w20_mps: float, severity: int, seed: int) -> None:
        """JSBSim's Milspec (Dryden) turbulence at MIL-F-8785C intensity `w20_mps` (wind at 20 ft),
        its generator seeded with `seed`; w20_mps = 0 switches turbulence off."""
        fdm = self.fdm
        fdm[P.TURB_RANDOM_SEED] = int(seed)
        fdm[P.TURB_TYPE] = P.TURB_TYPE_MILSPEC if w20_mps > 0.0 else 0
        fdm[P.TURB_W20_FPS] = float(w20_mps) * M_TO_FT
        fdm[P.TURB_SEVERITY] = int(severity)

    def total_wind_enu(self) -> np.ndarray:
        """Steady wind + gust + turbulence JSBSim applied on the last step (ENU m/s)."""
        fdm = self.fdm
        n, e, d = fdm[P.TOTAL_WIND_NORTH_FPS], fdm[P.TOTAL_WIND_EAST_FPS], fdm[P.TOTAL_WIND_DOWN_FPS]
        return np.array((e * FT_TO_M, n * FT_TO_M, -d * FT_TO_M))

    # ---- stepping --------------------------------------------------------------------------------
    def run(self) -> None:
        """One JSBSim step of dt_s."""
        if not self._run():
            raise SimulationError("JSBSim run() returned False")

    def body_accelerations(self) -> tuple[float, float, float, float, float, float]:
        """(udot, vdot, wdot [m/s^2], pdot, qdot, rdot [rad/s^2]) of the current state."""
        ud, vd, wd, pd, qd, rd = (g() for g in self._acc_get)
        return ud * FT_TO_M, vd * FT_TO_M, wd * FT_TO_M, pd, qd, rd

    def read_state(self, time_s: float) -> VehicleState:
        """The current JSBSim state in SI/ENU/FRD. DivergedError if it is not finite or not physical."""
        lat, lon, h, vn, ve, vd, phi, theta, psi, p, q, r, fx, fy, fz, vt, alpha = [g() for g in self._get]
        if not math.isfinite(
            lat + lon + h + vn + ve + vd + phi + theta + psi + p + q + r + fx + fy + fz + vt + alpha
        ):
            raise DivergedError(f"JSBSim state became non-finite at t = {time_s:.3f} s")
        if vt * FT_TO_M > _MAX_AIRSPEED_MPS or max(abs(p), abs(q), abs(r)) > _MAX_RATE_RADPS:
            raise DivergedError(
                f"JSBSim state left the envelope at t = {time_s:.3f} s "
                f"(airspeed {vt * FT_TO_M:.1f} m/s, rates {p:.1f}, {q:.1f}, {r:.1f} rad/s)"
            )
        k = self._inv_mass_lbf
        if psi > math.pi:
            psi -= 2.0 * math.pi
        return VehicleState(
            time_s,
            np.array(
                (
                    (lon - self.lon0) * self._m_per_rad_east,
                    (lat - self.lat0) * self._m_per_rad_north,
                    h * FT_TO_M - self.alt0_m,
                )
            ),  # fmt: skip
            np.array((ve * FT_TO_M, vn * FT_TO_M, -vd * FT_TO_M)),
            phi,
            theta,
            psi,
            np.array((p, q, r)),
            np.array((fx * k, fy * k, fz * k)),
            vt * FT_TO_M,
            alpha,
        )
