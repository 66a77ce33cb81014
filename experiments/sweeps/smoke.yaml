# Tiny sweep for tests and `python -m ssa_sim bench sweep`: 2 conditions x 2 seeds of a 4 s flight.
#   python -m ssa_sim sweep experiments/sweeps/smoke.yaml --workers 2 --out results/sweeps/smoke
name: smoke
base: smoke_base.yaml
seeds: [0, 1]
grid:
  condition:
    with_state: {condition: with_state}
    no_state: {condition: no_state}
