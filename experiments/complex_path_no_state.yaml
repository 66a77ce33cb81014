# Paper section 4.2.2 (Figure 12 right): helicopter WITHOUT its state estimate on the complex
# path, many waypoints, obstacles approached from various directions; stars force 10 m.
name: complex_path_no_state
description: Helicopter without state estimates, complex path (Fig. 12 right).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: helicopter
condition: no_state
cruise_speed_mps: 10.0
segmenter: bf_tree
sky: clear
mission: complex
duration_s: 1800
rates:
  camera_hz: 30
