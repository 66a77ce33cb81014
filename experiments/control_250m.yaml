# Paper section 4.2.2, control condition: the simple path with every waypoint at 250 m, well above the
# highest obstacle. The helicopter should not climb further (paper: mean 249.3 m, sigma 0.38 m).
name: control_250m
description: Helicopter with state estimates, simple path with all waypoints at 250 m (control).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle: helicopter
condition: with_state
cruise_speed_mps: 10.0
segmenter: bf_tree
sky: clear
mission:
  preset: simple
  all_heights_m: 250
  # at 250 m the stars only confirm the height: no settling
  settle: false
duration_s: 900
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
  # No horizon band (the `flown` preset has one, docs/defaults.md): the paper counts every pixel above
  # the projected horizon.
  horizon_band_deg: 0
  horizon_band_sigmas: 0
  # Clearance (section 4.1: the MAV should "ascend slightly more than necessary to put the obstacle at the
  # height of the camera"): the climb ends when the top sinks below the horizon, i.e. at camera height; the
  # filter lag alone left the 0.45 m body touching tops it had just climbed to (10 crashes in the 10 with-state
  # simple/complex runs of the paper-table sweep, at top + body radius). Hold = reached height + 2 m, flown slowly.
  clearance_m: 2.0
  # Fast rise, slow fall: a bin count that grows (an obstacle coming up) passes with 0.2 s, so a top just
  # above the camera seen at 20-30 m still leaves time to climb; the 1 s fall keeps the overshoot.
  filter_rise_tau_s: 0.2
camera:
  # Mounted under the body, at the bottom of its 0.45 m collision sphere (FRD: 0.15 m forward, 0.45 m
  # down). SSA sees what protrudes above the CAMERA's horizon; with the camera at the body centre a top
  # within 0.45 m below it was invisible and still hit the body (chimney 4 at 110 m, simple path, seeds 1
  # and 3). At the bottom, whatever the SSA cannot see passes under the body.
  offset_body_m: [0.15, 0.0, 0.45]
sensors:
  # The paper's simulator (SmartUAV, Paparazzi-like sensor models) evidently had no slowly varying GPS error:
  # its helicopter held sigma(h) = 0.38 m at 250 m. Paparazzi's NPS GPS has no bias random walk by default
  # either (conf/simulator/nps/nps_sensors_params_default.h). With the sensors' default u-blox-like bias
  # (2 m vertical, 120 s) the helicopter, which holds its ESTIMATED height, wanders with it (sigma 1.33 m
  # over 5 seeds); white noise only gave 0.69 / 0.73 m (seeds 0, 1). The realistic bias stays the default.
  gps:
    bias_std_horizontal_m: 0
    bias_std_vertical_m: 0
