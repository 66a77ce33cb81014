# Issue 14, "how good must the state estimate be?": the 250 m control (simple path, every waypoint at
# 250 m, shortened to 300 s) flown WITH state while a bias is added to the estimated roll and pitch
# (estimator.inject.attitude_bias_deg; positive = the estimate is nose-up / right-wing-down of the truth,
# so the projected horizon sits low and ground shows above it: the false-climb direction). The curve
# ends where "with state" climbs as far as "without state" (sensitivity_reference.yaml).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_attitude.yaml --workers 1 --out results/sweeps/sensitivity_attitude
#   python -m ssa_sim.report.sensitivity results/sweeps/sensitivity_attitude ...   (docs/sensitivity.md)
#
# 2 vehicles x 7 levels x 10 seeds = 140 runs of 300 simulated seconds.
name: sensitivity_attitude
base: ../control_250m.yaml
seeds: {start: 0, count: 10}
set: {duration_s: 300}
cells:
  - {levels: {vehicle: helicopter}, base: ../control_250m.yaml}
  - {levels: {vehicle: fixed_wing}, base: ../control_250m_fixed_wing.yaml, set: {condition: with_state}}
grid:
  estimator.inject.attitude_bias_deg: [0, 0.5, 1, 1.5, 2, 3, 4]
