# Paper section 4.3.2, control: the fixed wing (no state on the camera side) on the simple path with all
# waypoints at 250 m (paper: mean 252.3 m, sigma 0.70 m).
name: control_250m_fixed_wing
description: Fixed wing, no state, simple path with all waypoints at 250 m (control).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: fixed_wing
condition: no_state
cruise_speed_mps: 12.0   # the EasyStar trim airspeed
segmenter: bf_tree
sky: clear
mission:
  preset: simple
  all_heights_m: 250
  settle: false
  reach_radius_m: 30
duration_s: 900
rates:
  camera_hz: 30
