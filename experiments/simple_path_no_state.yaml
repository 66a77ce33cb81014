# Paper section 4.2.2 (Figure 12): helicopter WITHOUT its state estimate on the simple
# path A -> B -> A through the low buildings, the 14-storey building and the four chimneys.
# Stars (forced 10 m) at A and B. Any field can be overridden: --set condition=no_state --set seed=3
name: simple_path_no_state
description: Helicopter without state estimates (horizon assumed level), simple path (Fig. 12).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: helicopter
condition: no_state
cruise_speed_mps: 10.0
segmenter: bf_tree
sky: clear
mission: simple
duration_s: 900
rates:
  camera_hz: 30
ssa:
  # No state: a climb is only commanded while the autopilot's |pitch|, |roll| are "close enough to 0"
  # (section 4.2.1). The paper gives no value. This helicopter cruises at 10 m/s about 7 deg nose down
  # (drag), so the window must include that or the camera is never listened to in cruise (and real
  # obstacles are missed); with 8 deg the pitch-down of each re-acceleration is taken for obstacles,
  # the mechanism of section 4.2.2. (With the default 3 deg the 250 m control stays at 249.3 m.)
  no_state_gate_deg: 8
