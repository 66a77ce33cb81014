# Paper section 5 (Figure 15): the fixed wing (camera without state, one-way ADC link, only max S_b used)
# at 30 m at the far end of the park, ordered to descend to 0 m towards the group of trees. Each frame
# where the ADC value of max S_b exceeds the threshold while |roll|, |pitch| <= 5 deg raises the
# waypoint by 0.5 m. park_signal.png plots the camera signal against the threshold and the waypoint
# height over time, like Figure 15. Control: park_control_190m.yaml.
name: park_trees
description: Fixed wing in the park, 30 m, ordered down to 0 m towards the trees (section 5, Fig. 15).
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
mission: park
duration_s: 240
ssa:
  fixed_wing:
    sb_source: all     # section 5.1: the maximal bin sum over the 10 bins of the top half
output:
  signal_plot: park_signal.png
