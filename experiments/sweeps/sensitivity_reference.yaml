# Issue 14: the "without state" reference of the sensitivity curves: the same 300 s 250 m control flown
# with no state on the camera side (the paper's no-state helicopter and its fixed wing).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_reference.yaml --workers 1 --out results/sweeps/sensitivity_reference
#
# 2 cells x 10 seeds = 20 runs of 300 simulated seconds.
name: sensitivity_reference
base: ../control_250m_no_state.yaml
seeds: {start: 0, count: 10}
set: {duration_s: 300}
cells:
  - {levels: {vehicle: helicopter, condition: no_state}, base: ../control_250m_no_state.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state}, base: ../control_250m_fixed_wing.yaml}
