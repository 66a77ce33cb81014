"""Estimator tuning: what the filters assume about the sensors (matched to the sensor defaults)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.estimation.inject import InjectConfig

_DEG = math.pi / 180.0


class EstimatorConfig(StrictModel):
    """Noise assumptions of the filters. Angles rad, SI units.

    filter: "ins" (default) is one coupled GPS/INS EKF (ins.py) that also calibrates the IR neutral
    offsets; "decoupled" is an attitude EKF (gyros + IR + gated gravity) feeding a separate position /
    velocity KF (attitude.py, navigation.py): simpler, but IR offsets become attitude errors.
    """

    filter: Literal["ins", "decoupled"] = "ins"

    # --- attitude EKF: state [roll, pitch, yaw, bias_p, bias_q, bias_r, contrast]
    gyro_noise_std_radps: float = Field(0.5 * _DEG, gt=0)
    gyro_bias_std_radps: float = Field(0.5 * _DEG, gt=0)
    gyro_bias_tau_s: float = Field(5.0, gt=0)
    attitude_process_std_radps: float = Field(
        0.3 * _DEG, ge=0, description="extra angle random walk for model errors (rad/sqrt(s))"
    )
    ir_noise_std_counts: float = Field(2.5, gt=0, description="white noise plus offsets, as one std")
    ir_nominal_contrast: float = Field(150.0, gt=0)
    contrast_rate_std: float = Field(0.05, ge=0, description="relative contrast random walk per sqrt(s)")
    ir_offset_std_rad: float = Field(
        1.0 * _DEG, gt=0, description="prior std of the IR neutral offsets (ins)"
    )
    ir_offset_rate_std_rad: float = Field(
        0.01 * _DEG, ge=0, description="their random walk per sqrt(s) (ins)"
    )
    accel_noise_std_mps2: float = Field(0.2, ge=0, description="accelerometer white noise per sample (ins)")
    ins_accel_psd_mps2: float = Field(0.1, gt=0, description="velocity random walk, accel bias etc. (ins)")
    use_accel_gravity: bool = Field(True, description="gravity updates of the decoupled attitude EKF")
    accel_gravity_std_mps2: float = Field(1.5, gt=0)
    accel_gravity_gate_mps2: float = Field(0.5, gt=0, description="skip when | |f| - g | exceeds this")
    accel_gravity_max_rate_radps: float = Field(15.0 * _DEG, gt=0)
    accel_gravity_every: int = Field(12, ge=1, description="use every n-th accelerometer sample")
    course_min_speed_mps: float = Field(2.0, gt=0, description="GPS course observes yaw above this speed")
    course_extra_std_rad: float = Field(3.0 * _DEG, ge=0, description="sideslip / crab allowance")
    initial_yaw_std_rad: float = Field(math.pi, gt=0)
    # --- navigation KF: state [position ENU (3), velocity ENU (3)], accelerometers as input
    accel_psd_mps2: float = Field(
        0.3,
        gt=0,
        description="decoupled nav KF: velocity random walk from accel/attitude errors, m/s/sqrt(s)",
    )
    gps_latency_s: float = Field(0.2, ge=0)
    gps_position_std_horizontal_m: float = Field(2.2, gt=0)
    gps_position_std_vertical_m: float = Field(4.5, gt=0)
    gps_velocity_std_horizontal_mps: float = Field(0.5, gt=0)
    gps_velocity_std_vertical_mps: float = Field(0.5, gt=0)
    # --- errors injected on the output (the sensitivity study; ssa_sim.estimation.inject): none by default
    inject: InjectConfig = InjectConfig()
