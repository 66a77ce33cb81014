"""`bench soak`: its helpers, and a short real soak (3 runs) in a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from ssa_sim.sweep.bench import growth_per_run, open_gl_contexts

ROOT = Path(__file__).resolve().parents[2]


def test_growth_is_the_least_squares_slope():
    assert growth_per_run([100.0, 101.0, 102.0, 103.0]) == pytest.approx(1.0)
    assert growth_per_run([100.0, 110.0, 100.0, 100.0, 100.0]) == pytest.approx(-1.0)  # one spike, then flat
    assert growth_per_run([5.0]) == 0.0


def test_no_context_without_pyrender():
    code = "from ssa_sim.sweep.bench import open_gl_contexts as f; import sys; print(f(), 'pyrender' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.stdout.split() == ["0", "False"]
    assert open_gl_contexts() >= 0


@pytest.mark.slow
def test_short_soak_reports_memory_and_one_context():
    env = {**os.environ, "LP_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "PYOPENGL_PLATFORM": "egl"}
    base = ROOT / "experiments" / "sweeps" / "smoke_base.yaml"
    out = subprocess.run([sys.executable, "-m", "ssa_sim", "bench", "soak", str(base), "--runs", "3", "--warmup", "1",
                          "--duration", "1"], capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)  # fmt: skip
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    runs = [ln for ln in lines if ln.startswith("run ")]
    assert len(runs) == 4 and "(warm-up)" in runs[0]
    assert all("gl_contexts 1" in ln for ln in runs)  # one renderer context per process, reused by every run
    assert lines[-2] == "gl_contexts_open 1"
    metric, value = lines[-1].split()
    assert metric == "rss_growth_mb_per_run"
    float(value)


@pytest.mark.parametrize(
    "args", [["--runs", "1"], ["--warmup", "-1"], ["--duration", "0"], ["--duration", "nan"]]
)
def test_bad_soak_arguments_are_one_line(args):
    out = subprocess.run([sys.executable, "-m", "ssa_sim", "bench", "soak", *args], capture_output=True, text=True,
                         cwd=ROOT, timeout=60)  # fmt: skip
    assert out.returncode == 2 and len(out.stderr.splitlines()) == 1 and out.stderr.startswith("error: --")
