# Paper section 4.3 (Figure 12 right, red cross): the EasyStar-class fixed wing WITHOUT state on the
# camera side (one-way ADC link), complex path. No slow-down; detections raise the next waypoint by
# 0.5 m per frame from the aircraft's height while |roll| <= 5 deg,
# -5 <= pitch <= 20 deg (see ssa.fixed_wing below) (paper: 1 crash, each with theta_r > theta_max).
name: complex_path_fixed_wing
description: Fixed wing, no state on the camera side, complex path (Fig. 12 right).
seed: 0
world: worlds/tudelft_campus.yaml
vehicle:
  kind: fixed_wing
  params:
    # A gentle descent (0.5 m/s, nose near trim), as in the park experiments. This autopilot descends by
    # pitching down (about -9.5 deg at the default 2.5 m/s); the no-state camera is then outside its -5 deg
    # window and blind, and after the 10 m stars the aircraft flew down onto roofs it never saw (4 of the
    # 6 crashes of complex seeds 0-4, none explained by theta_r). Paparazzi descends mainly by throttle.
    autopilot: {altitude: {descent_max_mps: 0.5}}
condition: no_state
cruise_speed_mps: 12.0   # the EasyStar trim airspeed
segmenter: bf_tree
sky: clear
mission:
  preset: complex
  settle: false        # a fixed wing cannot hover at a star: it takes the height and flies on
  reach_radius_m: 30
duration_s: 2400
rates:
  camera_hz: 30
ssa:
  fixed_wing:
    # Section 4.3.1: the fixed-wing strategy is "identical to that of the rotary wing" without the
    # slow-down, i.e. climb from where it is while an obstacle is seen. So a detection sets the waypoint
    # to the aircraft's height and raises it by 0.5 m per frame from there (the paper's own suggestion in
    # 5.2), and every raising frame puts it at least 10 m above the aircraft: the camera is blind below
    # its own pitch, so the climb (8-14 deg nose up) hides the obstacle after 2-8 frames, which at 0.5 m
    # per frame gave 1-4 m steps and top clips (aerospace / architecture towers at their roof height,
    # seeds 0, 1). 10 m = the autopilot's full climb (2.5 m/s, saturated at 6.25 m of height error) for ~4 s.
    # At most 20 m above the aircraft: uncapped, 15 m/s of waypoint ran ~100 m above it on the chimneys
    # (simple, seed 0: a climb to 186 m). The paper's section 5.1 Paparazzi module (raise_mode: increment,
    # no cap) stays available; with it a detection during the descent after a star only starts to matter
    # once (height - 10 m) / 0.5 m frames have passed (seed 0: the architecture tower hit at 20 m).
    raise_mode: to_aircraft_height
    raise_min_lead_m: 10.0
    raise_lead_max_m: 20.0
    # Pitch window [-5, +20] deg (FixedWingConfig default; roll +-5 deg): nose-down shows ground above the
    # assumed level horizon, nose-up only hides obstacles. With the paper's symmetric +-5 deg
    # (pitch_up_window_deg: 5) the raising stopped whenever the EasyStar climbed (5-8 deg nose up):
    # 34-60 attitude refusals and 3.6 / 2.6 crashes per run (simple / complex, seeds 0-4).
    pitch_up_window_deg: 20.0
    # Raise only after the attitude has been back inside the window for 1 s (> 3 x the 0.3 s bin filter):
    # otherwise the roll-out of every turn (ground seen at 25 deg of bank, still in the filtered sums)
    # raised the waypoint by raise_min_lead_m (control seeds 0, 1: +10 m at B, mean 253.5 / 255.7 m).
    attitude_settle_s: 1.0
    # Known limit (seeds 0-4): the descents to 10 m after a star are flown at ~-9.5 deg pitch, outside the
    # window, i.e. blind; the 14.5 m block campus_b7_3_1_0 before P4 is met at roof height at the end of
    # the descent (not explained by theta_r > theta_max: its top was at the aircraft's height when seen).
sensors:
  # GPS white noise only, as the paper's simulator (see simple_path.yaml).
  gps:
    bias_std_horizontal_m: 0
    bias_std_vertical_m: 0
