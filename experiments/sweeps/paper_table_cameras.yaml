# The paper table (paper_table.yaml) flown with the post-render camera models of issue 12: `uav_cmos`
# (a small digital camera, JPEG) and `analog_link` (a 2010 FPV video link). The ideal camera's table is
# paper_table.yaml itself; docs/results.md puts the three side by side.
#
#   python -m ssa_sim sweep experiments/sweeps/paper_table_cameras.yaml --out results/sweeps/paper_table_cameras
#
# 9 cells x 2 cameras x 5 seeds = 90 runs of 900-1800 simulated seconds (about an hour on 2 cores).
name: paper_table_cameras
base: ../simple_path.yaml
seeds: {start: 0, count: 5}
grid:
  camera:
    uav_cmos: {camera.effects: uav_cmos}
    analog_link: {camera.effects: analog_link}
cells:
  - {levels: {vehicle: helicopter, condition: with_state, path: simple}, base: ../simple_path.yaml}
  - {levels: {vehicle: helicopter, condition: with_state, path: complex}, base: ../complex_path.yaml}
  - {levels: {vehicle: helicopter, condition: with_state, path: control_250m}, base: ../control_250m.yaml}
  - {levels: {vehicle: helicopter, condition: no_state, path: simple}, base: ../simple_path_no_state.yaml}
  - {levels: {vehicle: helicopter, condition: no_state, path: complex}, base: ../complex_path_no_state.yaml}
  - {levels: {vehicle: helicopter, condition: no_state, path: control_250m}, base: ../control_250m_no_state.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: simple}, base: ../simple_path_fixed_wing.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: complex}, base: ../complex_path_fixed_wing.yaml}
  - {levels: {vehicle: fixed_wing, condition: no_state, path: control_250m}, base: ../control_250m_fixed_wing.yaml}
