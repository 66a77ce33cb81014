# Issue 14 acceptance at 10 seeds: in 5 m/s of wind from the west with light turbulence, the fixed wing
# on the 250 m control (with state; without state with the 1.3 deg window and with the 5 deg window and attitude
# compensation, docs/sensitivity.md) and the
# helicopter with state over the WHOLE simple path (the wind sweep's helicopter runs stop at 300 s).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_acceptance.yaml --workers 2 --out results/sweeps/sensitivity_acceptance
#
# 4 cells x 10 seeds = 40 runs.
name: sensitivity_acceptance
base: ../sensitivity/simple_path_wind.yaml
seeds: {start: 0, count: 10}
cells:
  - {levels: {vehicle: helicopter, condition: with_state, path: simple}, base: ../sensitivity/simple_path_wind.yaml}
  - {levels: {vehicle: fixed_wing, condition: with_state, path: control_250m}, base: ../sensitivity/control_250m_fixed_wing_wind.yaml,
     set: {condition: with_state}}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m_window_1.3}, base: ../sensitivity/control_250m_fixed_wing_wind_window.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m_compensated}, base: ../sensitivity/control_250m_fixed_wing_wind_compensated.yaml}
