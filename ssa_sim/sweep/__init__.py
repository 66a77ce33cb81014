"""Batch sweeps: grids of experiment runs on Dask distributed, resumable, aggregated into tables.

spec.py       the sweep file (SweepSpec, load_sweep)
plan.py       expansion into resolved runs before anything runs (expand, load_plan, RunSpec)
backend.py    what a sweep needs from ssa_sim.sim (Backend, SIM_BACKEND); testing.py has a toy one
cluster.py    LocalCluster / existing cluster, worker environment and set-up plugin
execute.py    run_plan: one Dask task per run, atomic result folders, resume, failures, retries
aggregate.py  table.csv / table.md per cell with the paper's figures (paper.py), plots.py
bench.py      the 2-over-1 worker speedup benchmark
"""
