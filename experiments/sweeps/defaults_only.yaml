# Experiments written with only world, mission and vehicle (the `flown` defaults fill in the rest), on the
# campus paths and the generated obstacle course (issue 16: defaults that fly). 3 cells x 5 seeds.
#
#   python -m ssa_sim sweep experiments/sweeps/defaults_only.yaml --out results/sweeps/defaults_only
name: defaults_only
base: ../defaults_only/simple_path.yaml
seeds: {start: 0, count: 5}
cells:
  - {levels: {path: simple}, base: ../defaults_only/simple_path.yaml}
  - {levels: {path: complex}, base: ../defaults_only/complex_path.yaml}
  - {levels: {path: obstacle_course}, base: ../defaults_only/obstacle_course.yaml}
