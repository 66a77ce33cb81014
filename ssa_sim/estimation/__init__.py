"""State estimation: attitude EKF and navigation KF (filterpy) behind `Estimator`."""

from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.estimation.estimator import EstimatedState, Estimator

__all__ = ["EstimatedState", "Estimator", "EstimatorConfig"]
