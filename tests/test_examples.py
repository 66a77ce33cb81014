"""The examples run as a user runs them (a plug-in segmenter and policy registered from a script)."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow


@pytest.mark.parametrize(
    ("script", "expect"),
    [
        ("custom_segmenter.py", "segmenter otsu_blue_example: 0 crashes"),
        ("custom_policy.py", "policy cautious_ascend: 0 crashes"),
        # not train_sb3.py: it needs the rl extra (stable-baselines3, torch), not installed for the tests
    ],
)
def test_example_runs(script, expect, tmp_path):
    out = subprocess.run([sys.executable, str(ROOT / "examples" / script), "--duration", "8"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)  # fmt: skip
    assert out.returncode == 0, out.stderr[-2000:]
    assert expect in out.stdout
