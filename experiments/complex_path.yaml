# Paper section 4.2 (Figure 9 right, Figure 10 right): helicopter WITH its state estimate on the complex
# path, many waypoints, obstacles approached from various directions; stars force 10 m.
name: complex_path
description: Helicopter with state estimates, complex path on the TU Delft campus (Fig. 10 right).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: helicopter
condition: with_state
cruise_speed_mps: 10.0
segmenter: bf_tree
sky: clear
mission: complex
duration_s: 1800
rates:
  camera_hz: 30
