# Paper section 4.3 (Figure 12 left, red crosses): the EasyStar-class fixed wing WITHOUT state on the
# camera side (one-way ADC link), simple path. No slow-down; detections raise the next waypoint by
# 0.5 m per frame while |roll|, |pitch| <= 5 deg (paper: 2 crashes, each with theta_r > theta_max).
name: simple_path_fixed_wing
description: Fixed wing, no state on the camera side, simple path (Fig. 12 left).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: fixed_wing
condition: no_state
cruise_speed_mps: 12.0   # the EasyStar trim airspeed
segmenter: bf_tree
sky: clear
mission:
  preset: simple
  settle: false        # a fixed wing cannot hover at a star: it takes the height and flies on
  reach_radius_m: 30
duration_s: 1200
rates:
  camera_hz: 30
