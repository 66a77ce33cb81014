"""SIGINT / SIGTERM sent to `run` and `sweep` subprocesses mid-flight: exit 130 / 143 within 2 s with one
line, no temporary folder left, finished results kept, and `sweep --resume` runs exactly the rest."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOY = "ssa_sim.sweep.testing:TOY_BACKEND"
SMOKE_BASE = ROOT / "experiments" / "sweeps" / "smoke_base.yaml"  # open field, ground-truth segmenter
ENV = {**os.environ, "LP_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "PYOPENGL_PLATFORM": "egl"}
STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143}
LIMIT_S = 2.0


def _start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "ssa_sim", *args], cwd=ROOT, env=ENV, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip


def _wait_for(cond, proc: subprocess.Popen, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"process ended (status {proc.returncode}) before it could be signalled:\n{err}")
        assert time.monotonic() < deadline, "timed out waiting for the process to get going"
        time.sleep(0.05)


def _signal_and_wait(proc: subprocess.Popen, sig: int) -> tuple[float, str, str]:
    t0 = time.monotonic()
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    return time.monotonic() - t0, out, err


def _check_one_line(err: str, sig: int) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert "Traceback" not in err and "WARNING" not in err, err
    ours = [ln for ln in lines if ln.startswith("interrupted")]
    assert ours == [lines[-1]] and signal.Signals(sig).name in ours[0], err
    # Anything else on stderr is an INFO log line written before the signal (e.g. the cluster address).
    assert all(ln.startswith("INFO ") for ln in lines[:-1]), err


def _temporaries(folder: Path) -> list[Path]:
    return [p for p in folder.rglob(".*") if p.name.endswith((".tmp", ".old"))]


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_run_interrupted_mid_flight(sig, tmp_path):
    out = tmp_path / "res" / "run"
    (tmp_path / "res").mkdir()
    proc = _start(["run", str(SMOKE_BASE), "--set", "duration_s=600", "--out", str(out), "--no-progress"])
    _wait_for(lambda: any(p.name.endswith(".tmp") for p in (tmp_path / "res").iterdir()), proc)
    time.sleep(1.5)  # well inside the flight (renderer built, loop running)
    dt, _, err = _signal_and_wait(proc, sig)
    assert proc.returncode == STATUS[sig], err
    assert dt <= LIMIT_S, f"took {dt:.2f} s"
    _check_one_line(err, sig)
    assert list((tmp_path / "res").iterdir()) == []  # no result, no temporary folder


@pytest.mark.slow
def test_interrupted_rerun_keeps_the_finished_result(tmp_path):
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "ssa_sim", "run", str(SMOKE_BASE), "--set", "duration_s=1",
                           "--out", str(out), "--no-progress"], cwd=ROOT, env=ENV, capture_output=True,
                          text=True, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = _start(["run", str(SMOKE_BASE), "--set", "duration_s=600", "--out", str(out), "--no-progress"])
    _wait_for(lambda: any(p.name.endswith(".tmp") for p in tmp_path.iterdir()), proc)
    time.sleep(1.0)
    dt, _, err = _signal_and_wait(proc, signal.SIGTERM)
    assert proc.returncode == 143 and dt <= LIMIT_S, (dt, err)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # the earlier result, untouched
    assert _temporaries(tmp_path) == []


def _toy_sweep(tmp_path: Path, n: int) -> tuple[Path, Path]:
    log_dir = tmp_path / "log"
    log_dir.mkdir()
    (tmp_path / "base.yaml").write_text("name: toy\nduration_s: 5\n")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        textwrap.dedent(f"""\
        name: sig
        base: base.yaml
        seeds: {{count: {n}}}
        set: {{sleep_s: 1.0, log_dir: "{log_dir}"}}
    """)
    )
    return sweep, log_dir


def _attempts(log_dir: Path) -> list[str]:
    p = log_dir / "attempts.txt"
    return [ln.split()[0] for ln in p.read_text().splitlines() if ln.strip()] if p.exists() else []


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_sweep_interrupted_then_resumed(sig, tmp_path):
    n = 8
    sweep, log_dir = _toy_sweep(tmp_path, n)
    out = tmp_path / "out"
    common = [
        str(sweep),
        "--out",
        str(out),
        "--workers",
        "2",
        "--backend",
        TOY,
        "--no-progress",
        "--no-plots",
    ]
    proc = _start(["sweep", *common])
    runs = out / "runs"
    # Signalled with runs finished and runs in progress (their temporary folders exist).
    _wait_for(
        lambda: runs.is_dir() and len(list(runs.glob("*/summary.json"))) >= 2 and _temporaries(runs), proc
    )
    dt, _, err = _signal_and_wait(proc, sig)
    assert proc.returncode == STATUS[sig], err
    assert dt <= LIMIT_S, f"took {dt:.2f} s"
    _check_one_line(err, sig)
    assert _temporaries(out) == []
    done = {p.parent.name for p in runs.glob("*/summary.json")}
    assert 2 <= len(done) < n
    for name in done:  # every finished run is whole
        summary = json.loads((runs / name / "summary.json").read_text())
        assert summary["completed"] is True and (runs / name / "trajectory.csv").is_file()
    assert {p.name for p in runs.iterdir()} == done  # no other folder (no failure folder either)
    man = json.loads((out / "manifest.json").read_text())
    assert man["interrupted"] is True and man["counts"]["cancelled"] == n - len(done)
    n_attempts = len(_attempts(log_dir))

    res = subprocess.run([sys.executable, "-m", "ssa_sim", "sweep", *common, "--resume"], cwd=ROOT, env=ENV,
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert f"{n - len(done)} ok, {len(done)} skipped" in res.stdout
    new = _attempts(log_dir)[n_attempts:]
    man = json.loads((out / "manifest.json").read_text())
    resumed = {Path(r["dir"]).name for r in man["runs"] if r["status"] == "ok"}
    assert resumed.isdisjoint(done) and len(resumed) == n - len(done)
    assert sorted(new) == sorted(name.rsplit("_", 1)[1] for name in resumed)  # exactly the missing runs


@pytest.mark.slow
def test_real_sweep_terminated_mid_run(tmp_path):
    sweep = ROOT / "experiments" / "sweeps" / "smoke.yaml"
    out = tmp_path / "out"
    proc = _start(["sweep", str(sweep), "--out", str(out), "--workers", "2", "--no-progress", "--no-plots",
                   "--set", "duration_s=600"])  # fmt: skip
    _wait_for(lambda: (out / "runs").is_dir() and len(_temporaries(out / "runs")) >= 2, proc, timeout_s=180)
    time.sleep(1.5)  # the workers are flying
    dt, _, err = _signal_and_wait(proc, signal.SIGTERM)
    assert proc.returncode == 143, err
    assert dt <= LIMIT_S, f"took {dt:.2f} s"
    _check_one_line(err, signal.SIGTERM)
    assert _temporaries(out) == []
    man = json.loads((out / "manifest.json").read_text())
    assert man["interrupted"] is True and man["counts"]["cancelled"] == 4
