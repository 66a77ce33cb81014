"""The state estimator the autopilots fly on, one step per physics tick.

Default (`EstimatorConfig.filter = "ins"`): one coupled GPS/INS EKF (ins.py) with attitude, gyro
biases, IR contrast and IR neutral offsets, position and velocity. Option "decoupled": an attitude EKF
(attitude.py: gyros + thermopiles + gated gravity) feeding a position/velocity KF (navigation.py).
Both are filterpy filters, both handle the GPS latency with a buffer of their own past states, and both
take the yaw from the GPS course above `course_min_speed_mps` (no magnetometer: in hover the yaw
integrates the gyro and its reported std grows).

Usage: est = Estimator(EstimatorConfig(), physics_hz, seed); est.reset(initial_state_or_None);
then every tick `nav = est.step(sensor_suite.step(tick, true_state))`.

A pitot sample (Measurements.airspeed) is passed through as `pitot_airspeed_mps` (held between
samples; None without a pitot), which the fixed-wing autopilot flies. `cfg.inject` corrupts the output
(ssa_sim.estimation.inject) for the sensitivity study; with no injection nothing is drawn or changed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.estimation.attitude import PITCH, ROLL, YAW, AttitudeFilter
from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.inject import Injector
from ssa_sim.estimation.ins import POS, VEL, InsFilter
from ssa_sim.estimation.navigation import NavigationFilter
from ssa_sim.frames import rot_enu_from_body
from ssa_sim.noise import delay_ticks
from ssa_sim.sensors.suite import Measurements
from ssa_sim.state import VehicleState


@dataclass(slots=True)
class EstimatedState:
    """The estimate at one physics tick (SI, ENU world, FRD body, radians).

    attitude_std_rad: (3,) 1-sigma of (roll, pitch, yaw); position_std_m: (3,) of ENU position;
    velocity_std_mps: (3,) of ENU velocity. body_rates_radps: bias-corrected gyro (p, q, r).
    """

    time_s: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    position_enu_m: np.ndarray
    velocity_enu_mps: np.ndarray
    body_rates_radps: np.ndarray
    attitude_std_rad: np.ndarray
    position_std_m: np.ndarray
    velocity_std_mps: np.ndarray
    pitot_airspeed_mps: float | None = None  # the last pitot sample, None without a pitot

    @property
    def height_m(self) -> float:
        return float(self.position_enu_m[2])


class Estimator:
    """`Estimator(cfg, physics_hz)`; `reset(initial)`; `step(meas) -> EstimatedState` every tick."""

    def __init__(self, cfg: EstimatorConfig | None = None, physics_hz: float = 120.0, seed: int = 0):
        self.cfg = cfg or EstimatorConfig()
        inj = self.cfg.inject
        self.injector = Injector(inj, seed, physics_hz) if inj.active else None
        self.pitot_airspeed_mps: float | None = None
        self.physics_hz = float(physics_hz)
        self.dt = 1.0 / self.physics_hz
        self.latency_ticks = delay_ticks(self.cfg.gps_latency_s, physics_hz, "gps_latency_s", "estimator")
        self.ins = InsFilter(self.cfg, physics_hz, self.latency_ticks) if self.cfg.filter == "ins" else None
        self.att = AttitudeFilter(self.cfg, physics_hz)
        self.nav = NavigationFilter(self.cfg, physics_hz, self.latency_ticks)
        self._yaw_hist = np.zeros(self.latency_ticks + 1)
        self._n = 0
        self.gravity_updates = 0
        self.reset(None)

    def reset(self, initial: VehicleState | None = None, keep_calibration: bool = False) -> None:
        """Start from a known state (e.g. on the runway / in hover before take-off) or from nothing:
        level attitude, unknown yaw (first GPS course), position from the first GPS fix.

        keep_calibration (ins filter): keep the learnt gyro biases, IR contrast and IR neutral offsets,
        as after a respawn of the same airframe mid-run.
        """
        if self.ins is not None:
            if initial is None:
                self.ins.reset(0.0, 0.0, None, None, None, keep_calibration)
            else:
                self.ins.reset(
                    initial.roll_rad,
                    initial.pitch_rad,
                    initial.yaw_rad,
                    initial.position_enu_m,
                    initial.velocity_enu_mps,
                    keep_calibration,
                )
        if initial is None:
            self.att.reset(0.0, 0.0, None, None)
            self.nav.reset(None, None)
        else:
            self.att.reset(initial.roll_rad, initial.pitch_rad, initial.yaw_rad, None)
            self.nav.reset(initial.position_enu_m, initial.velocity_enu_mps)
        self._yaw_hist[:] = self.att.ekf.x[YAW]
        self._n = 0
        self.gravity_updates = 0
        if self.injector is not None:
            self.injector.reset()

    def step(self, meas: Measurements) -> EstimatedState:
        out = self._step_ins(meas) if self.ins is not None else self._step_decoupled(meas)
        if meas.airspeed is not None:
            self.pitot_airspeed_mps = float(meas.airspeed)
        if self.pitot_airspeed_mps is not None:
            out.pitot_airspeed_mps = self.pitot_airspeed_mps
        if self.injector is not None:
            self.injector.apply(out)
        return out

    def _step_ins(self, meas: Measurements) -> EstimatedState:
        cfg = self.cfg
        ins = self.ins
        ins.predict(meas.gyro, meas.accel)
        if meas.ir is not None:
            ins.update_ir(meas.ir)
        fix = meas.gps
        if fix is not None:
            ins.update_gps(fix.position_enu_m, fix.velocity_enu_mps)
            ve, vn = float(fix.velocity_enu_mps[0]), float(fix.velocity_enu_mps[1])
            speed = math.hypot(ve, vn)
            if speed > cfg.course_min_speed_mps:
                std = math.hypot(cfg.gps_velocity_std_horizontal_mps / speed, cfg.course_extra_std_rad)
                ins.update_course(math.atan2(ve, vn), std)
        x = ins.ekf.x
        pd = ins.ekf.P.diagonal()
        return EstimatedState(
            time_s=meas.time_s,
            roll_rad=float(x[ROLL]),
            pitch_rad=float(x[PITCH]),
            yaw_rad=float(x[YAW]),
            position_enu_m=x[POS : POS + 3].copy(),
            velocity_enu_mps=x[VEL : VEL + 3].copy(),
            body_rates_radps=ins.rates.copy(),
            attitude_std_rad=np.sqrt(pd[:3]),
            position_std_m=np.sqrt(pd[POS : POS + 3]),
            velocity_std_mps=np.sqrt(pd[VEL : VEL + 3]),
        )

    def _step_decoupled(self, meas: Measurements) -> EstimatedState:
        cfg = self.cfg
        att, nav = self.att, self.nav
        att.predict(meas.gyro)
        if meas.ir is not None:
            att.update_ir(meas.ir)
        x = att.ekf.x
        r_wb = rot_enu_from_body(x[ROLL], x[PITCH], x[YAW])
        if cfg.use_accel_gravity and self._n % cfg.accel_gravity_every == 0 and nav.initialised:
            if att.update_gravity(meas.accel, r_wb.T @ nav.kf.x[3:]):
                self.gravity_updates += 1
                x = att.ekf.x
                r_wb = rot_enu_from_body(x[ROLL], x[PITCH], x[YAW])
        nav.predict(r_wb @ meas.accel)
        if meas.gps is not None:
            fix = meas.gps
            nav.update_gps(fix.position_enu_m, fix.velocity_enu_mps)
            ve, vn = float(fix.velocity_enu_mps[0]), float(fix.velocity_enu_mps[1])
            speed = math.hypot(ve, vn)
            if speed > cfg.course_min_speed_mps:
                std = math.hypot(cfg.gps_velocity_std_horizontal_mps / speed, cfg.course_extra_std_rad)
                # yaw at the tick the fix was valid (stored at index tick + 1)
                yaw_then = (
                    self._yaw_hist[(self._n + 1 - self.latency_ticks) % self._yaw_hist.shape[0]]
                    if self.latency_ticks > 0
                    else x[YAW]
                )
                att.update_course(math.atan2(ve, vn), std, float(yaw_then))
            x = att.ekf.x
        self._n += 1
        self._yaw_hist[self._n % self._yaw_hist.shape[0]] = x[YAW]
        p_att = att.ekf.P
        p_nav = nav.kf.P
        return EstimatedState(
            time_s=meas.time_s,
            roll_rad=float(x[ROLL]),
            pitch_rad=float(x[PITCH]),
            yaw_rad=float(x[YAW]),
            position_enu_m=nav.kf.x[:3].copy(),
            velocity_enu_mps=nav.kf.x[3:].copy(),
            body_rates_radps=att.rates.copy(),
            attitude_std_rad=np.sqrt(p_att.diagonal()[:3]),
            position_std_m=np.sqrt(p_nav.diagonal()[:3]),
            velocity_std_mps=np.sqrt(p_nav.diagonal()[3:]),
        )
