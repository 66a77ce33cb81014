# The results table of the paper's section 4 (de Croon et al., Sky Segmentation Approach): the helicopter
# with and without its state estimate and the fixed wing without state, each on the simple path, the
# complex path and the 250 m control (simple path with every waypoint at 250 m). One experiment file per
# cell; seeds vary the sensor noise (and everything else drawn from the run seed).
#
#   python -m ssa_sim sweep experiments/sweeps/paper_table.yaml --out results/sweeps/paper_table
#
# 9 cells x 5 seeds = 45 runs of 900-1800 simulated seconds. table.md puts the paper's figures beside
# ours (ssa_sim/sweep/paper.py); plots/tracks_*.png are the Figures 10-12 analogues.
name: paper_table
base: ../simple_path.yaml
seeds: {start: 0, count: 5}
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
