"""Every sweep shipped in experiments/sweeps/ expands: each run's experiment validates and each
label agrees with its run, as `sweep --dry-run` checks (a contract over every entry, like check_env)."""

from __future__ import annotations

import pytest
import yaml
from sweep_helpers import ROOT

from ssa_sim.sweep.backend import SIM_BACKEND
from ssa_sim.sweep.plan import load_plan

# The folder also holds the experiments its sweeps are based on (smoke_base.yaml): a sweep has cells or a grid.
SWEEPS = [p for p in sorted((ROOT / "experiments" / "sweeps").glob("*.yaml"))
          if {"cells", "grid"} & set(yaml.safe_load(p.read_text()))]  # fmt: skip


def test_the_sweeps_folder_is_found():
    assert len(SWEEPS) >= 10


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.stem)
def test_shipped_sweep_expands_into_distinct_runs(path):
    plan = load_plan(path, SIM_BACKEND)
    assert plan.runs
    assert len({r.config_hash for r in plan.runs}) == len(plan.runs)
    assert len({r.dir_name for r in plan.runs}) == len(plan.runs)
