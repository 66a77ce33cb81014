# Issue 14: the no-state fixed wing (the paper's one-way link, 5 deg window) in 5 m/s wind with light
# turbulence, its autopilot subtracting the ground that the level-horizon camera sees at the
# autopilot's own attitude estimate (ssa.fixed_wing.attitude_compensation; docs/sensitivity.md).
# Without it, turbulence rolls the ground above the level line into the outer bins and raises the
# waypoint (control_250m_fixed_wing_wind.yaml: about +50 m).
#   python -m ssa_sim run experiments/sensitivity/control_250m_fixed_wing_wind_compensated.yaml
base: control_250m_fixed_wing_wind.yaml
name: control_250m_fixed_wing_wind_compensated
description: Fixed wing, no state, 250 m control, 5 m/s wind, light turbulence, attitude compensation.
ssa:
  fixed_wing:
    attitude_compensation: true
