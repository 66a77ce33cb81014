"""Sweeps of real (short) simulations: experiments/sweeps/smoke.yaml through the real backend."""

from __future__ import annotations

import os

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # before anything imports OpenGL

import json  # noqa: E402
from pathlib import Path  # noqa: E402

from sweep_helpers import ROOT, cli  # noqa: E402

from ssa_sim.sweep.backend import SIM_BACKEND  # noqa: E402
from ssa_sim.sweep.execute import run_dir, run_plan  # noqa: E402
from ssa_sim.sweep.plan import SweepPlan, load_plan  # noqa: E402

SMOKE = ROOT / "experiments" / "sweeps" / "smoke.yaml"
TIMING_KEYS = ("wall_time_s", "rtf")


def _strip(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


def test_same_run_gives_identical_results_in_process_and_through_dask(tmp_path, client):
    full = load_plan(SMOKE, SIM_BACKEND)
    run = next(r for r in full.runs if r.cell == "no_state")  # the condition where noise matters most
    plan = SweepPlan(full.name, full.source, full.axes, (run,), full.retries, full.spec)

    SIM_BACKEND.run(run.cfg, tmp_path / "local", progress=False)
    res = run_plan(plan, tmp_path / "dask", client, SIM_BACKEND, progress=False)
    assert res.counts["ok"] == 1, res.failures
    a, b = tmp_path / "local", run_dir(tmp_path / "dask", run)
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    assert _strip(sa) == _strip(sb)
    assert sa["sim_time_s"] > 0 and sa["camera_frames"] > 0
    for name in ("trajectory.csv", "events.csv", "config.yaml"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_cli_smoke_sweep_completes_and_writes_the_table(tmp_path):
    out = tmp_path / "out"
    res = cli("sweep", str(SMOKE), "--workers", "2", "--out", str(out), "--no-progress", timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "4 ok, 0 skipped (complete), 0 failed" in res.stdout
    table = (out / "table.md").read_text()
    assert "| with_state | 2 / 2 | 0 |" in table and "| no_state | 2 / 2 | 0 |" in table
    rows = (out / "table.csv").read_text().splitlines()
    assert rows[0].startswith("cell,condition,n_runs,n_ok,n_failed")
    assert len(rows) == 3
    for p in out.glob("runs/*"):  # folders are named by the run's config hash
        assert json.loads((p / "summary.json").read_text())["config_hash"][:12] == p.name.rsplit("_", 1)[1]
    assert len(list(out.glob("runs/*/summary.json"))) == 4
    assert (out / "plots" / "heights.png").exists()
    # Again with --resume: every run is recognised as complete (same config hash), none runs.
    again = cli(
        "sweep", str(SMOKE), "--workers", "1", "--out", str(out), "--no-progress", "--resume", "--no-plots"
    )
    assert again.returncode == 0, again.stderr[-3000:]
    assert "0 ok, 4 skipped (complete), 0 failed" in again.stdout


def test_cli_unknown_parameter_path_of_the_real_experiment_exit_2(tmp_path):
    sweep = tmp_path / "bad.yaml"
    sweep.write_text(f"base: {SMOKE.parent / 'smoke_base.yaml'}\ngrid:\n  ssa.tau_q: [1, 2]\n")
    res = cli("sweep", str(sweep), "--out", str(tmp_path / "out"))
    assert res.returncode == 2
    assert res.stderr.strip() == f"error: {sweep}: grid.ssa.tau_q.1: ssa.tau_q: unknown key"
    assert not Path(tmp_path / "out").exists()


def test_each_worker_builds_its_renderer_once_and_reuses_it(tmp_path, client):
    from ssa_sim.sweep.testing import renderer_cache_size

    plan = load_plan(SMOKE, SIM_BACKEND)  # 4 runs, one world and sky: one renderer per worker
    res = run_plan(plan, tmp_path / "out", client, SIM_BACKEND, progress=False)
    assert res.counts["ok"] == 4, res.failures
    runs_per_pid = {}
    for r in res.records:
        runs_per_pid[r["pid"]] = runs_per_pid.get(r["pid"], 0) + 1
    pids, cached = client.run(os.getpid), client.run(renderer_cache_size)  # worker address -> value
    sizes = {pids[a]: cached[a] for a in pids}
    assert max(runs_per_pid.values()) >= 2
    for pid in runs_per_pid:
        assert sizes[pid] == 1, (runs_per_pid, sizes)
