# Issue 14: the no-state fixed wing in 5 m/s wind with light turbulence, with the attitude window its
# thresholds imply (1.3 deg; docs/sensitivity.md, "The attitude window in turbulence") instead of the
# paper's 5 deg, with which turbulence puts ground above the level line and raises the waypoint.
# It holds the control, but it is no fix: on the paths it is blind in turbulence and crashes more
# (sensitivity_window.yaml: 3 and 5 crashes per run on simple / complex, against 1 and 0 with 5 deg).
#   python -m ssa_sim run experiments/sensitivity/control_250m_fixed_wing_wind_window.yaml
base: control_250m_fixed_wing_wind.yaml
name: control_250m_fixed_wing_wind_window
description: Fixed wing, no state, 250 m control, 5 m/s wind, light turbulence, 1.3 deg attitude window.
ssa:
  fixed_wing:
    attitude_window_deg: 1.3
