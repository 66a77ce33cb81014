# Issue 14 acceptance: the fixed wing on the 250 m control in 5 m/s of wind with light turbulence.
# It carries a pitot and flies its AIRSPEED (12 m/s). Holding 12 m/s of GPS ground speed instead, it
# would fly at 7 m/s of airspeed with the wind behind it (below its 8 m/s stall guard) and 17 m/s into it.
#   python -m ssa_sim run experiments/sensitivity/control_250m_fixed_wing_wind.yaml
base: ../control_250m_fixed_wing.yaml
name: control_250m_fixed_wing_wind
description: Fixed wing, no state, 250 m control, 300 s, 5 m/s wind from the west, light turbulence.
duration_s: 300
wind: {speed_mps: 5, from_deg: 270, turbulence: light}
sensors:
  pitot: {enabled: true}
