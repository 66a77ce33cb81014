# Issue 14: what the autopilot's attitude compensation (ssa.fixed_wing.attitude_compensation) does where
# there ARE obstacles. It holds the 250 m control in turbulence (sensitivity_wind.yaml, path
# control_250m_compensated); here: does subtracting the expected ground delay real detections? The
# no-state fixed wing on the simple and complex paths, in calm air and in 5 m/s with light turbulence,
# with the paper's rule (off) and compensated (on).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_compensation.yaml --workers 2 --out results/sweeps/sensitivity_compensation
#
# 2 paths x 2 airs x 2 settings x 10 seeds = 80 runs (full missions, ~700 simulated s each).
name: sensitivity_compensation
base: ../simple_path_fixed_wing.yaml
seeds: {start: 0, count: 10}
set: {wind.from_deg: 300, sensors.pitot.enabled: true}
cells:
  - {levels: {path: simple}, base: ../simple_path_fixed_wing.yaml}
  - {levels: {path: complex}, base: ../complex_path_fixed_wing.yaml}
grid:
  wind:
    calm: {wind.speed_mps: 0, wind.turbulence: none}
    5_light: {wind.speed_mps: 5, wind.turbulence: light}
  ssa.fixed_wing.attitude_compensation: [false, true]
