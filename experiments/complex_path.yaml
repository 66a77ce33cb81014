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
duration_s: 2400
rates:
  camera_hz: 30
ssa:
  # Low-pass time constant of the bin sums (section 4.1: the filter's lag makes the helicopter climb a
  # little beyond the height where the obstacle sinks below the horizon, so the body clears it). With
  # 0.3 s the margin (~0.3 m at 1 m/s) is smaller than the GPS height error and the body radius: the
  # helicopter clipped the tops of the architecture tower and a chimney (3 crashes, simple path, seed 0).
  filter_tau_s: 1.0
  # Threshold on a centre bin. A thin obstacle (a 3.5 m chimney is ~12 px wide near by) stops the climb
  # while its top is still tau_b / width px above the horizon: with the default 30 px the helicopter
  # clipped a chimney top (1 crash, simple path, seed 0); with 15 px it cleared everything.
  tau_b_px: 15
