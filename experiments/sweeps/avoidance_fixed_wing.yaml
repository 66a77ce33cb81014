# Issue 13: the fixed wing's envelope cells of avoidance_acceptance.yaml alone (same cell names), to add
# seeds to them when the helicopter's longer runs do not fit the time:
#
#   nice -n 5 python -m ssa_sim sweep experiments/sweeps/avoidance_fixed_wing.yaml --workers 1 \
#       --seeds 3,4,5 --out results/sweeps/avoidance_fixed_wing
name: avoidance_fixed_wing
base: ../simple_path_fixed_wing.yaml
seeds: {start: 0, count: 10}
cells:
  - {levels: {policy: envelope, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: complex}, base: ../avoidance/complex_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: control_250m}, base: ../avoidance/control_250m_envelope.yaml}
