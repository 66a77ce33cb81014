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
ssa:
  # No state: a climb is only commanded while the autopilot's |pitch|, |roll| are "close enough to 0"
  # (section 4.2.1). The paper gives no value. This helicopter cruises at 10 m/s about 7 deg nose down
  # (drag), so the window must include that or the camera is never listened to in cruise (and real
  # obstacles are missed); with 8 deg the pitch-down of each re-acceleration is taken for obstacles,
  # the mechanism of section 4.2.2. (With the default 3 deg the 250 m control stays at 249.3 m.)
  no_state_gate_deg: 8
