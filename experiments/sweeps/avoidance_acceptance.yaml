# Issue 13's acceptance cells and the references they are compared with (cells of avoidance.yaml under
# the same names and experiment files, so run folders are shared with --resume): the fixed wing's
# envelope policy (one-way and two-way link) beside raise_waypoint on the simple and complex paths and
# the 250 m control, and the helicopter's ascend_or_deviate beside ascend-only on the simple and complex
# paths and the city. avoidance.yaml adds deviate and the helicopters' 250 m controls.
#
#   python -m ssa_sim sweep experiments/sweeps/avoidance_acceptance.yaml --workers 2 \
#       --out results/sweeps/avoidance10
name: avoidance_acceptance
base: ../simple_path.yaml
seeds: {start: 0, count: 10}
cells:
  - {levels: {policy: envelope, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: complex}, base: ../avoidance/complex_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: control_250m}, base: ../avoidance/control_250m_envelope.yaml}
  - {levels: {policy: envelope_two_way, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope_two_way.yaml}
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: simple}, base: ../simple_path_fixed_wing.yaml}
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: complex}, base: ../complex_path_fixed_wing.yaml}
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: control_250m}, base: ../control_250m_fixed_wing.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: simple}, base: ../avoidance/simple_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: complex}, base: ../avoidance/complex_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks_ascend_or_deviate.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: simple}, base: ../simple_path.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: complex}, base: ../complex_path.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks.yaml}
