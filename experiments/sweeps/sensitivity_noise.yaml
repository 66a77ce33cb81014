# Issue 14: the 250 m control (300 s) with state while white noise is added to the estimated roll and
# pitch (estimator.inject.attitude_noise_deg, independent every physics tick), and with an attitude lag
# (estimator.inject.attitude_lag_s). Companion of sensitivity_attitude.yaml (bias).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_noise.yaml --workers 1 --out results/sweeps/sensitivity_noise
#
# 2 vehicles x 6 levels x 10 seeds = 120 runs of 300 simulated seconds.
name: sensitivity_noise
base: ../control_250m.yaml
seeds: {start: 0, count: 10}
set: {duration_s: 300}
cells:
  - {levels: {vehicle: helicopter}, base: ../control_250m.yaml}
  - {levels: {vehicle: fixed_wing}, base: ../control_250m_fixed_wing.yaml, set: {condition: with_state}}
grid:
  estimator.inject.attitude_noise_deg: [0, 0.5, 1, 2, 4, 8]
