# A very short real experiment for the sweep tests and `bench sweep`: a few seconds of helicopter flight
# over the open field (no obstacles), segmented with the renderer's ground-truth sky mask so no trained
# tree is needed. Not a paper experiment.
name: sweep_smoke
description: Short helicopter flight over the open field, for sweep tests and benchmarks.
world: worlds/open_field.yaml
vehicle: helicopter
segmenter: ground_truth
mission:
  waypoints:
    - {x_m: 0, y_m: 0, height_m: 10}
    - {x_m: 300, y_m: 0}
duration_s: 4
output:
  plots: false
