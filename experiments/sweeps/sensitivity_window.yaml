# Issue 14: what the narrower attitude window of the no-state fixed wing costs where there ARE obstacles.
# In turbulence the paper's 5 deg window lets ground above the level line raise the waypoint on the
# 250 m control (sensitivity_wind.yaml); 1.3 deg is the width its thresholds imply (docs/sensitivity.md).
# A narrower window also refuses more frames, so detections on the paths may come later: measured here
# in calm air and in 5 m/s with light turbulence, on the simple and complex paths, no state.
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_window.yaml --workers 2 --out results/sweeps/sensitivity_window
#
# 2 paths x 2 airs x 2 windows x 5 seeds = 40 runs (full missions, ~700 simulated s each).
name: sensitivity_window
base: ../simple_path_fixed_wing.yaml
seeds: {start: 0, count: 5}
set: {wind.from_deg: 300, sensors.pitot.enabled: true}
cells:
  - {levels: {path: simple}, base: ../simple_path_fixed_wing.yaml}
  - {levels: {path: complex}, base: ../complex_path_fixed_wing.yaml}
grid:
  wind:
    calm: {wind.speed_mps: 0, wind.turbulence: none}
    5_light: {wind.speed_mps: 5, wind.turbulence: light}
  ssa.fixed_wing.attitude_window_deg: [5, 1.3]
