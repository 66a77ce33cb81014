"""A result says which code and which policy made it, and a bad --set value is blamed on the --set
(issue 30, items 7 and 11)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from ssa_sim.errors import ConfigError
from ssa_sim.sim.experiment import load_experiment

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "experiments" / "simple_path.yaml"


def test_bad_set_value_is_blamed_on_the_set():
    with pytest.raises(ConfigError) as info:
        load_experiment(EXP, ["ssa.tau_b_px=abc"])
    assert info.value.source == "--set ssa.tau_b_px=abc"
    assert info.value.field == "ssa.tau_b_px"


def test_bad_file_value_is_still_blamed_on_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base: {EXP}\nssa: {{tau_b_px: abc}}\n")
    with pytest.raises(ConfigError) as info:
        load_experiment(bad, ["ssa.filter_tau_s=1.0"])
    assert info.value.source == str(bad)


def test_resolved_config_names_the_default_policy():
    assert load_experiment(EXP).ssa.policy == "ascend"
    assert (
        load_experiment(ROOT / "experiments" / "simple_path_fixed_wing.yaml").ssa.policy == "raise_waypoint"
    )


def test_summary_names_version_commit_and_policy(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run(
        [sys.executable, "-m", "ssa_sim", "run", str(EXP), "--out", str(out), "--no-progress",
         "--set", "duration_s=1", "--set", "output.plots=false"],
        capture_output=True, text=True, cwd=ROOT, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["policy"] == "ascend"
    assert summary["ssa_sim_version"]
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=ROOT
    ).stdout.strip()
    if head:  # a checkout: the commit is git's (possibly marked dirty)
        assert summary["ssa_sim_commit"].removesuffix("-dirty") == head
    cfg = yaml.safe_load((out / "config.yaml").read_text())
    assert cfg["ssa"]["policy"] == "ascend"
