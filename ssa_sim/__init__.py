"""ssa_sim: a testbed for the Sky Segmentation Approach (SSA) to obstacle avoidance of small UAVs."""

__version__ = "0.1.0"
