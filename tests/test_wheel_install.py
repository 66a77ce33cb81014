"""A built wheel carries what a run needs: from an empty folder, with only the wheel's contents on the
path (no checkout beside it), a shipped experiment runs and names its commit (issue 30, item 10)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_runs_a_shipped_experiment_from_an_empty_folder(tmp_path):
    wheels = tmp_path / "wheels"
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(wheels), str(ROOT)],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert built.returncode == 0, built.stderr[-3000:]
    (wheel,) = wheels.glob("ssa_sim-*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        z.extractall(site)
    assert "ssa_sim/_data/worlds/tudelft_campus.yaml" in names
    assert "ssa_sim/_data/experiments/simple_path.yaml" in names
    assert "ssa_sim/_data/aircraft/helicopter.yaml" in names
    empty = tmp_path / "empty"
    empty.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site), "PYOPENGL_PLATFORM": "egl"}
    r = subprocess.run(
        [sys.executable, "-m", "ssa_sim", "run", "experiments/simple_path.yaml", "--out", "out", "--no-progress",
         "--set", "duration_s=1", "--set", "output.plots=false"],
        capture_output=True, text=True, cwd=empty, env=env, timeout=300,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    summary = json.loads((empty / "out" / "summary.json").read_text())
    assert summary["policy"] == "ascend" and summary["ssa_sim_version"]
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=ROOT
    ).stdout.strip()
    if head:
        assert summary["ssa_sim_commit"] == head
