# Issue 14, "how much wind does each vehicle stand?": steady wind from 300 deg (a head/tail wind on the
# east-west legs with a crosswind part) from calm to 10 m/s, turbulence light to severe (MIL-F-8785C; the
# fixed wing in JSBSim's Milspec model, the helicopter in ssa_sim.world.wind.DrydenLite). The helicopter
# with state flies the simple path (its obstacles; crashes count), the fixed wing the 250 m control with
# and without state (false climbs count), carrying its pitot; all runs 300 s. The fourth cell is the
# no-state fixed wing with its attitude window narrowed to the 1.3 deg that its thresholds imply
# (docs/sensitivity.md): the paper's 5 deg lets turbulence put ground above the level line; 1.3 deg
# stops that, but blinds it to real obstacles (sensitivity_window.yaml).
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_wind.yaml --workers 1 --out results/sweeps/sensitivity_wind
#
# 4 cells x 6 wind levels x 10 seeds = 240 runs of 300 simulated seconds.
name: sensitivity_wind
base: ../simple_path.yaml
seeds: {start: 0, count: 10}
set: {duration_s: 300, wind.from_deg: 300, sensors.pitot.enabled: true}
cells:
  - {levels: {vehicle: helicopter, condition: with_state, path: simple, window_deg: '-'}, base: ../simple_path.yaml}
  - {levels: {vehicle: fixed_wing, condition: with_state, path: control_250m, window_deg: '-'}, base: ../control_250m_fixed_wing.yaml, set: {condition: with_state}}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m, window_deg: '5'}, base: ../control_250m_fixed_wing.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m, window_deg: '1.3'}, base: ../control_250m_fixed_wing.yaml,
     set: {ssa.fixed_wing.attitude_window_deg: 1.3}}
grid:
  wind:
    calm: {wind.speed_mps: 0, wind.turbulence: none}
    2.5_light: {wind.speed_mps: 2.5, wind.turbulence: light}
    5_light: {wind.speed_mps: 5, wind.turbulence: light}
    5_moderate: {wind.speed_mps: 5, wind.turbulence: moderate}
    7.5_moderate: {wind.speed_mps: 7.5, wind.turbulence: moderate}
    10_severe: {wind.speed_mps: 10, wind.turbulence: severe}
