# Issue 13's acceptance cells (see avoidance.yaml, whose cells these are, under the same names): the
# fixed wing's envelope policy on the simple and complex paths and the 250 m control, the helicopter's
# ascend_or_deviate on the simple and complex paths and the city, and ascend-only in the city.
#
#   nice -n 5 python -m ssa_sim sweep experiments/sweeps/avoidance_acceptance.yaml --workers 1 \
#       --out results/sweeps/avoidance_acceptance
name: avoidance_acceptance
base: ../simple_path.yaml
seeds: {start: 0, count: 10}
cells:
  - {levels: {policy: envelope, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: complex}, base: ../avoidance/complex_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: control_250m}, base: ../avoidance/control_250m_envelope.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: simple}, base: ../avoidance/simple_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: complex}, base: ../avoidance/complex_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks_ascend_or_deviate.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks.yaml}
