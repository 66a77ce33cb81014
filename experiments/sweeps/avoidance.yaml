# Issue 13: avoidance beyond ascend-only. Every policy on every vehicle it flies, on the campus's simple
# path, complex path and 250 m control, and the helicopter across the procedural city (worlds/
# city_blocks.yaml, the paper's "large city"). Helicopter cells with state, fixed-wing cells without
# (the one-way link) unless the policy level says two_way. docs/avoidance.md holds the table.
#
#   python -m ssa_sim sweep experiments/sweeps/avoidance.yaml --workers 1 --out results/sweeps/avoidance
#
# The acceptance cells alone, with more seeds: experiments/sweeps/avoidance_acceptance.yaml (same cell
# names and experiment files, so its run folders can be copied here and skipped with --resume).
name: avoidance
base: ../simple_path.yaml
seeds: {start: 0, count: 10}
# cells in the order they matter (runs go roughly in this order): the new policies first, deviate last
cells:
  # fixed wing, the envelope policy over the one-way link
  - {levels: {policy: envelope, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: complex}, base: ../avoidance/complex_path_envelope.yaml}
  - {levels: {policy: envelope, vehicle: fixed_wing, path: control_250m}, base: ../avoidance/control_250m_envelope.yaml}
  # fixed wing, the envelope policy over the two-way link (camera projects the true horizon)
  - {levels: {policy: envelope_two_way, vehicle: fixed_wing, path: simple}, base: ../avoidance/simple_path_envelope_two_way.yaml}
  # fixed wing, waypoint raising (the paper's policy; docs/results.md)
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: simple}, base: ../simple_path_fixed_wing.yaml}
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: complex}, base: ../complex_path_fixed_wing.yaml}
  - {levels: {policy: raise_waypoint, vehicle: fixed_wing, path: control_250m}, base: ../control_250m_fixed_wing.yaml}
  # helicopter, the paper's arbitration
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: simple}, base: ../avoidance/simple_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: complex}, base: ../avoidance/complex_path_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: control_250m}, base: ../avoidance/control_250m_ascend_or_deviate.yaml}
  - {levels: {policy: ascend_or_deviate, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks_ascend_or_deviate.yaml}
  # helicopter, ascend-only (the paper's policy; its campus cells are docs/results.md's)
  - {levels: {policy: ascend, vehicle: helicopter, path: simple}, base: ../simple_path.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: complex}, base: ../complex_path.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: control_250m}, base: ../control_250m.yaml}
  - {levels: {policy: ascend, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks.yaml}
  # helicopter, deviation only (it never leaves A on the campus at 10 m: the complex cell is cut at 1200 s)
  - {levels: {policy: deviate, vehicle: helicopter, path: simple}, base: ../simple_path.yaml, set: {ssa.policy: deviate}}
  - {levels: {policy: deviate, vehicle: helicopter, path: complex}, base: ../complex_path.yaml, set: {ssa.policy: deviate, duration_s: 1200}}
  - {levels: {policy: deviate, vehicle: helicopter, path: control_250m}, base: ../control_250m.yaml, set: {ssa.policy: deviate}}
  - {levels: {policy: deviate, vehicle: helicopter, path: city}, base: ../avoidance/city_blocks.yaml, set: {ssa.policy: deviate}}
