# Issue 13, thin structures level with the camera: does the height dither (ssa.deviate.dither_m) make the
# deviating policies see them? The generated course (worlds/obstacle_course.yaml) has a gantry 80 m from
# each end whose beam top lies within [-0.4, +0.6] m of the 10 m flight, i.e. level with the camera, and
# eight random obstacles between. Default-only helicopter (the flown preset), A -> B -> A at 10 m.
#
#   python -m ssa_sim sweep experiments/sweeps/avoidance_thin.yaml --workers 1 --out results/sweeps/avoidance_thin
name: avoidance_thin
base: ../defaults_only/obstacle_course.yaml
seeds: {start: 0, count: 10}
cells:
  - {levels: {policy: ascend, dither: "0"}, set: {ssa.policy: ascend}}
  - {levels: {policy: ascend_or_deviate, dither: "0"}, set: {ssa.policy: ascend_or_deviate}}
  - {levels: {policy: ascend_or_deviate, dither: "0.5"}, set: {ssa.policy: ascend_or_deviate, ssa.deviate.dither_m: 0.5}}
  - {levels: {policy: deviate, dither: "0"}, set: {ssa.policy: deviate}}
  - {levels: {policy: deviate, dither: "0.5"}, set: {ssa.policy: deviate, ssa.deviate.dither_m: 0.5}}
