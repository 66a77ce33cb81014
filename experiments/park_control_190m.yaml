# Paper section 5, control: the park experiment with every waypoint at 190 m (the paper: no climb above 190 m).
name: park_control_190m
description: Fixed wing in the park at 190 m (control of section 5).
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
ssa:
  fixed_wing:
    sb_source: all     # section 5.1: the maximal bin sum over the 10 bins of the top half
output:
  signal_plot: park_signal.png
