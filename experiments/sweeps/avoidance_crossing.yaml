# The helicopter's ascend_or_deviate cells of avoidance_acceptance.yaml with the crossing floor on
# (ssa.deviate.crossing, off by default): the table "Results after the crossing floor" of
# docs/avoidance.md. Seeds 10-14 were the development seeds, 0-9 the measured table.
#
#   python -m ssa_sim sweep experiments/sweeps/avoidance_crossing.yaml --workers 2 --out results/sweeps/avoidance_crossing
name: avoidance_crossing
base: ../simple_path.yaml
seeds: {start: 0, count: 10}
set: {ssa.deviate.crossing: true}
cells:
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: complex}, base: ../avoidance/complex_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: simple}, base: ../avoidance/simple_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks_ascend_or_deviate.yaml}
