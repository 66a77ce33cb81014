"""SSA perception (horizon projection, bins, filtered detection) and the ascend-only policies."""

from ssa_sim.ssa.bins import BinMeasurement, HorizonBinner, paper_bin_step_x_px
from ssa_sim.ssa.config import FixedWingConfig, SsaConfig, default_centre_bins
from ssa_sim.ssa.detector import Detection, Detector, SsaPerception
from ssa_sim.ssa.fixed_wing import AdcLink, FixedWingPolicy
from ssa_sim.ssa.horizon import HorizonLine, project_horizon, up_in_camera
from ssa_sim.ssa.policy import Decision, RotorcraftPolicy

__all__ = [
    "AdcLink",
    "BinMeasurement",
    "Decision",
    "Detection",
    "Detector",
    "FixedWingConfig",
    "FixedWingPolicy",
    "HorizonBinner",
    "HorizonLine",
    "RotorcraftPolicy",
    "SsaConfig",
    "SsaPerception",
    "default_centre_bins",
    "paper_bin_step_x_px",
    "project_horizon",
    "up_in_camera",
]
