"""Every experiment file shipped in experiments/ (its subfolders too, but not the sweeps, missions or
segmentation scripts) loads and validates, as `run` would load it."""

from __future__ import annotations

from pathlib import Path

import pytest

from ssa_sim.sim.experiment import load_experiment

ROOT = Path(__file__).resolve().parents[2]
NOT_EXPERIMENTS = {"sweeps", "missions", "segmentation"}  # sweep files, mission presets, scripts
FILES = sorted(p for p in (ROOT / "experiments").rglob("*.yaml")
               if not NOT_EXPERIMENTS & set(p.relative_to(ROOT / "experiments").parts[:-1]))  # fmt: skip


def test_the_experiments_are_found():
    assert len(FILES) >= 20


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT / "experiments")))
def test_shipped_experiment_loads(path):
    cfg = load_experiment(path)
    assert cfg.duration_s > 0
