# Issue 14: the wind sweep's no-state fixed wing (paper's one-way link, 5 deg window) with the autopilot's
# attitude compensation (ssa.fixed_wing.attitude_compensation: it subtracts the ground the level-horizon
# camera sees at the autopilot's own attitude estimate; docs/sensitivity.md). The same air, seeds and
# 300 s controls as sensitivity_wind.yaml, whose cells it joins in the report and the plot:
#
#   python -m ssa_sim sweep experiments/sweeps/sensitivity_wind_compensated.yaml --workers 2 --out results/sweeps/sensitivity_wind_compensated
#   python -m ssa_sim.report.sensitivity --wind results/sweeps/sensitivity_wind results/sweeps/sensitivity_wind_compensated
#
# 1 cell x 6 wind levels x 10 seeds = 60 runs of 300 simulated seconds.
name: sensitivity_wind_compensated
base: ../control_250m_fixed_wing.yaml
seeds: {start: 0, count: 10}
set: {duration_s: 300, wind.from_deg: 300, sensors.pitot.enabled: true}
cells:
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m_compensated, window_deg: '5'}, base: ../control_250m_fixed_wing.yaml,
     set: {ssa.fixed_wing.attitude_compensation: true}}
grid:
  wind:
    calm: {wind.speed_mps: 0, wind.turbulence: none}
    2.5_light: {wind.speed_mps: 2.5, wind.turbulence: light}
    5_light: {wind.speed_mps: 5, wind.turbulence: light}
    5_moderate: {wind.speed_mps: 5, wind.turbulence: moderate}
    7.5_moderate: {wind.speed_mps: 7.5, wind.turbulence: moderate}
    10_severe: {wind.speed_mps: 10, wind.turbulence: severe}
