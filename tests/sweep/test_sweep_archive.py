"""The sweep.yaml kept in a sweep's output folder expands to the same runs as the sweep it came from,
though it lies in another folder than the experiments its relative `base:` paths named (issue 30)."""

from __future__ import annotations

from pathlib import Path

from ssa_sim.sweep.backend import resolve_backend
from ssa_sim.sweep.execute import write_effective_sweep
from ssa_sim.sweep.plan import load_plan

ROOT = Path(__file__).resolve().parents[2]


def _runs(plan):
    return [(r.name, r.config_hash, str(r.base.resolve())) for r in plan.runs]


def test_archived_sweep_lists_the_same_runs(tmp_path):
    backend = resolve_backend()
    src = ROOT / "experiments" / "sweeps" / "paper_table.yaml"  # cells with relative `base:` paths
    plan = load_plan(src, backend)
    archived = write_effective_sweep(tmp_path / "out", plan)
    again = load_plan(archived, backend)
    assert _runs(again) == _runs(plan)
    assert again.name == plan.name


def test_archived_grid_level_bases_are_anchored(tmp_path):
    exp = ROOT / "experiments"
    sweep = tmp_path / "src" / "s.yaml"
    sweep.parent.mkdir()
    # A sweep next to the shipped experiments would hide the bug; copy it beside relative links instead.
    (tmp_path / "src" / "exp").symlink_to(exp, target_is_directory=True)
    sweep.write_text(
        "name: g\nbase: exp/simple_path.yaml\nseeds: [0, 1]\nset: {duration_s: 5}\n"
        "grid:\n  vehicle:\n    helicopter: {base: exp/simple_path.yaml}\n"
        "    fixed_wing: {base: exp/simple_path_fixed_wing.yaml}\n",
        encoding="utf-8",
    )
    backend = resolve_backend()
    plan = load_plan(sweep, backend)
    archived = write_effective_sweep(tmp_path / "out", plan)
    assert _runs(load_plan(archived, backend)) == _runs(plan)
