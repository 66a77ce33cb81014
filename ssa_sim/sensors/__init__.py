"""Sensors: gyros and accelerometers (imu), IR thermopiles (infrared), GPS (gps) and the suite."""

from ssa_sim.sensors.gps import GpsConfig, GpsFix
from ssa_sim.sensors.imu import AccelConfig, GyroConfig
from ssa_sim.sensors.infrared import SKY_CONTRAST, InfraredConfig, ir_counts
from ssa_sim.sensors.suite import Measurements, SensorsConfig, SensorSuite

__all__ = [
    "AccelConfig",
    "GpsConfig",
    "GpsFix",
    "GyroConfig",
    "InfraredConfig",
    "Measurements",
    "SKY_CONTRAST",
    "SensorSuite",
    "SensorsConfig",
    "ir_counts",
]
