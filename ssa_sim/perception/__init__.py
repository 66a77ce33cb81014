"""SSA perception: horizon projection, bins, low-pass filtered detection (paper section 4.1)."""

from ssa_sim.perception.bins import BinMeasurement, HorizonBinner, paper_bin_step_x_px
from ssa_sim.perception.config import PerceptionConfig, default_centre_bins
from ssa_sim.perception.detector import Detection, Detector, SsaPerception
from ssa_sim.perception.horizon import HorizonLine, project_horizon, up_in_camera

__all__ = [
    "BinMeasurement",
    "Detection",
    "Detector",
    "HorizonBinner",
    "HorizonLine",
    "PerceptionConfig",
    "SsaPerception",
    "default_centre_bins",
    "paper_bin_step_x_px",
    "project_horizon",
    "up_in_camera",
]
