"""A reader that closes stdout early (`sweep --dry-run | head -1`) ends the command quietly, exit 141,
with no traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOY = "ssa_sim.sweep.testing:TOY_BACKEND"  # cheap to validate, so a long listing costs nothing


def test_closed_stdout_gives_141_and_no_traceback(tmp_path):
    (tmp_path / "base.yaml").write_text("name: toy\nduration_s: 5\n")
    (tmp_path / "sweep.yaml").write_text(
        "name: pipe\nbase: base.yaml\nseeds: {count: 2000}\n"
    )  # ~160 kB listed
    proc = subprocess.Popen([sys.executable, "-m", "ssa_sim", "sweep", str(tmp_path / "sweep.yaml"), "--dry-run",
                             "--backend", TOY], cwd=ROOT, env={**os.environ, "PYOPENGL_PLATFORM": "egl"},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    first = proc.stdout.readline()
    proc.stdout.close()  # what `head -1` does after its line
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == 141
    assert first.startswith("sweep pipe:")
    assert "Traceback" not in err, err
