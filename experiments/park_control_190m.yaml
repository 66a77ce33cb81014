# Paper section 5, control: the park experiment with every waypoint at 190 m (the paper: no climb above 190 m).
name: park_control_190m
description: Fixed wing in the park at 190 m (control of section 5).
# The park experiments of section 5 are the paper's own settings, not the campus-validated ones.
defaults: paper
seed: 0
world: worlds/park.yaml
vehicle:
  kind: fixed_wing
  params:
    # A gentle descent (0.5 m/s, about -0.6 deg pitch). This autopilot descends by pitching down, and the
    # camera, assuming a level horizon, counts the ground above it as obstacle: at the default 2.5 m/s
    # (about -8 deg) or at 1 m/s (-3..-5 deg, inside the +-5 deg window) it raises the waypoint on its own
    # pitch. Paparazzi descends mainly by throttle, nose near trim, which is what this setting imitates.
    autopilot: {altitude: {descent_max_mps: 0.5}}
condition: no_state
cruise_speed_mps: 12.0   # the EasyStar trim airspeed
segmenter: bf_tree
sky: clear
mission:
  preset: park
  all_heights_m: 190   # every waypoint at 190 m: the aircraft should not climb further
duration_s: 240
camera:
  # The BlackFin counts obstacle pixels in the top half of its image (section 5.1) and knows nothing of
  # its mount. Tilted up 3 deg, the top half starts 3 deg above the horizontal in level flight, so the
  # small nose-down of the descent (and of the roll-out of a turn) does not show ground in it; without
  # the tilt those transients raised the waypoint to 36 m before the trees were ever in view.
  tilt_deg: 3.0
  ssa_assumes_untilted: true
ssa:
  fixed_wing:
    sb_source: all     # section 5.1: the maximal bin sum over the 10 bins of the top half
    # The paper's suggestion (5.2): set the waypoint at once to the aircraft's height on a detection,
    # then raise it by 0.5 m per frame.
    raise_mode: to_aircraft_height
    # Section 5.1's window as flown: |roll|, |pitch| <= 5 deg (the package default opens the nose-up side
    # to 20 deg for the campus climbs; the park approach is a descent, where the nose-down side matters).
    pitch_up_window_deg: 5.0
output:
  signal_plot: park_signal.png
