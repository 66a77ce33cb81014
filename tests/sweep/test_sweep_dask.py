"""The sweep machinery on a real 2-worker LocalCluster, with the toy backend (runs of ~0.1-0.6 s)."""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from concurrent.futures import Future
from pathlib import Path

from sweep_helpers import TOY, cli

from ssa_sim.sweep.aggregate import aggregate
from ssa_sim.sweep.execute import run_dir, run_plan
from ssa_sim.sweep.plan import load_plan
from ssa_sim.sweep.testing import TOY_BACKEND, environ_get


def _attempts(log_dir: Path) -> list[tuple[str, int]]:
    p = log_dir / "attempts.txt"
    if not p.exists():
        return []
    return [(h, int(pid)) for h, pid in (line.split() for line in p.read_text().splitlines() if line.strip())]


def _in_thread(fn, *args, **kwargs) -> Future:
    """fn(*args, **kwargs) in a daemon thread: a sweep that hangs fails its test at `result(timeout)`
    instead of hanging the session (a pool's thread would be joined at exit)."""
    fut: Future = Future()

    def target():
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            fut.set_exception(exc)

    threading.Thread(target=target, daemon=True).start()
    return fut


def test_workers_are_single_threaded_processes_with_egl_set_before_any_import(client):
    info = client.scheduler_info()["workers"]
    assert len(info) == 2 and all(w["nthreads"] == 1 for w in info.values())
    for var, want in (("PYOPENGL_PLATFORM", "egl"), ("LP_NUM_THREADS", "1"), ("OMP_NUM_THREADS", "1")):
        assert set(client.run(environ_get, var).values()) == {want}, var
    assert len(set(client.run(os.getpid).values()) | {os.getpid()}) == 3  # separate processes


def test_small_sweep_completes_with_results_table_and_plots(toy_files, tmp_path, client):
    path = toy_files("""
        name: small
        base: base.yaml
        seeds: [0, 1]
        grid:
          vehicle: {helicopter: {vehicle: helicopter}, fixed_wing: {vehicle: fixed_wing}}
          condition: {no_state: {use_state: false}}
          path: {simple: {path: simple}, control_250m: {path: control_250m}}
    """)
    plan = load_plan(path, TOY_BACKEND)
    res = run_plan(plan, tmp_path / "out", client, TOY_BACKEND, progress=False)
    assert res.counts == {"ok": 8, "skipped": 0, "failed": 0}
    pids = {r["pid"] for r in res.records}
    assert len(pids) == 2  # both worker processes took runs
    for r in plan.runs:
        s = json.loads((run_dir(tmp_path / "out", r) / "summary.json").read_text())
        assert s["sim_time_s"] == 5.0
    man = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert man["counts"]["ok"] == 8 and man["failures"] == []
    cells = aggregate(tmp_path / "out")
    assert [c.n_ok for c in cells] == [2, 2, 2, 2]
    table = (tmp_path / "out" / "table.md").read_text()
    assert "| fixed_wing-no_state-control_250m | 2 / 2 | 0 |" in table and "252.3" in table
    assert (tmp_path / "out" / "plots" / "tracks_fixed_wing-no_state.png").stat().st_size > 10_000
    assert (tmp_path / "out" / "plots" / "heights.png").exists()


def test_a_run_that_raises_is_recorded_and_the_sweep_goes_on(toy_files, tmp_path, client):
    path = toy_files("""
        base: base.yaml
        seeds: [0, 1, 2]
        grid:
          mode: {good: {}, bad: {fail: true}}
    """)
    plan = load_plan(path, TOY_BACKEND)
    res = run_plan(plan, tmp_path / "out", client, TOY_BACKEND, progress=False)
    assert res.counts == {"ok": 3, "skipped": 0, "failed": 3}
    bad = [r for r in plan.runs if r.cell == "bad"]
    for r in bad:
        folder = run_dir(tmp_path / "out", r)
        assert "RuntimeError: toy run asked to fail" in (folder / "error.txt").read_text()
        assert not (folder / "summary.json").exists()
    man = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert sorted(f["name"] for f in man["failures"]) == sorted(r.name for r in bad)
    assert all(f["error"] == "RuntimeError: toy run asked to fail" for f in man["failures"])
    cells = {c.cell: c for c in aggregate(tmp_path / "out", plots=False)}
    assert (cells["good"].n_ok, cells["good"].n_failed) == (3, 0)
    assert (cells["bad"].n_ok, cells["bad"].n_failed) == (0, 3)
    assert "| bad | 0 / 3 | 3 |" in (tmp_path / "out" / "table.md").read_text()


def test_killing_a_worker_mid_sweep_still_completes_every_run(toy_files, tmp_path, client):
    log_dir = tmp_path / "log"
    log_dir.mkdir()
    path = toy_files(f"""
        base: base.yaml
        seeds: {{count: 8}}
        set: {{sleep_s: 0.8, log_dir: "{log_dir}"}}
    """)
    plan = load_plan(path, TOY_BACKEND)
    client.wait_for_workers(2)
    fut = _in_thread(run_plan, plan, tmp_path / "out", client, TOY_BACKEND, progress=False)
    deadline = time.monotonic() + 30
    while len(_attempts(log_dir)) < 2:  # both workers are inside a run
        assert time.monotonic() < deadline, "runs did not start"
        time.sleep(0.05)
    pids = client.run(os.getpid)  # worker address -> pid
    victim = sorted(pids.values())[0]
    os.kill(victim, signal.SIGKILL)
    res = fut.result(timeout=60)
    assert res.counts == {"ok": 8, "skipped": 0, "failed": 0}
    for r in plan.runs:
        assert (run_dir(tmp_path / "out", r) / "summary.json").exists()
    att = _attempts(log_dir)
    killed = {h for h, pid in att if pid == victim}
    # The run the dead worker had started was run again, elsewhere, and finished there.
    assert any(pid != victim for h, pid in att if h in killed)
    assert victim not in {r["pid"] for r in res.records}
    assert not list((tmp_path / "out" / "runs").glob(".*"))  # the dead attempt's temporary folder is gone
    client.wait_for_workers(2, timeout=30)  # the nanny restarted it


def test_interrupted_sweep_resumed_runs_only_what_was_missing(toy_files, tmp_path):
    import subprocess
    import sys

    from sweep_helpers import ROOT

    log_dir = tmp_path / "log"
    log_dir.mkdir()
    path = toy_files(f"""
        base: base.yaml
        seeds: {{count: 10}}
        set: {{sleep_s: 0.5, log_dir: "{log_dir}"}}
    """)
    out = tmp_path / "out"
    args = [sys.executable, "-m", "ssa_sim", "sweep", str(path), "--out", str(out), "--workers", "2",
            "--backend", TOY, "--no-progress"]  # fmt: skip
    proc = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while len(list(out.glob("runs/*/summary.json"))) < 3:
        assert time.monotonic() < deadline and proc.poll() is None, "sweep did not get going"
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    done_before = {p.parent.name for p in out.glob("runs/*/summary.json")}
    assert 3 <= len(done_before) < 10
    man = json.loads((out / "manifest.json").read_text())
    assert man["interrupted"] is True and man["counts"]["cancelled"] > 0
    attempts_before = len(_attempts(log_dir))

    res = cli(
        "sweep", str(path), "--out", str(out), "--workers", "2", "--backend", TOY, "--resume", "--no-progress"
    )
    assert res.returncode == 0, res.stderr
    assert f"{10 - len(done_before)} ok, {len(done_before)} skipped" in res.stdout
    man = json.loads((out / "manifest.json").read_text())
    assert man["counts"]["ok"] + man["counts"]["skipped"] == 10
    resumed = {Path(r["dir"]).name for r in man["runs"] if r["status"] == "ok"}
    assert resumed.isdisjoint(done_before)
    # Nothing that was complete ran again: exactly one new attempt per missing run.
    new = _attempts(log_dir)[attempts_before:]
    assert len(new) == 10 - len(done_before)
    assert {h for h, _ in new} == {name.rsplit("_", 1)[1] for name in resumed}


def test_a_run_that_keeps_killing_its_worker_is_recorded_failed_not_hung(toy_files, tmp_path):
    from ssa_sim.sweep.cluster import WorkerSetup, start_local

    log_dir = tmp_path / "log"
    log_dir.mkdir()
    path = toy_files(f"""
        base: base.yaml
        seeds: [0, 1]
        retries: 1
        set: {{log_dir: "{log_dir}"}}
        grid:
          mode: {{good: {{}}, poison: {{die: true}}}}
    """)
    plan = load_plan(path, TOY_BACKEND)
    cluster, client = start_local(2, allowed_failures=1)  # give up after the second death
    try:
        client.register_plugin(WorkerSetup(None))
        # Seen once hung for good (load 13 on 2 cores: two poison runs pending on idle workers).
        res = _in_thread(run_plan, plan, tmp_path / "out", client, TOY_BACKEND, progress=False).result(
            timeout=120
        )
    finally:
        client.close()
        cluster.close()
    assert res.counts == {"ok": 2, "skipped": 0, "failed": 2}
    poison = {r.config_hash[:12] for r in plan.runs if r.cell == "poison"}
    tries = [h for h, _ in _attempts(log_dir) if h in poison]
    # Each poison run: 2 worker deaths (allowed_failures=1; a death also counts against the runs queued
    # on that worker, so a run may have started fewer times) -> KilledWorker -> resubmitted once -> again.
    assert sorted(set(tries)) == sorted(poison) and all(1 <= tries.count(h) <= 4 for h in poison)
    assert [r["resubmissions"] for r in res.records if r["cell"] == "poison"] == [1, 1]
    for f in res.failures:
        assert "KilledWorker" in f["error"]
        assert "KilledWorker" in (tmp_path / "out" / f["dir"] / "error.txt").read_text()


def test_cli_runs_on_an_existing_cluster_with_scheduler(toy_files, tmp_path, client):
    path = toy_files("""
        base: base.yaml
        seeds: [0, 1, 2]
    """)
    out = tmp_path / "out"
    address = client.scheduler.address
    res = cli(
        "sweep", str(path), "--scheduler", address, "--out", str(out), "--backend", TOY, "--no-progress"
    )
    assert res.returncode == 0, res.stderr
    assert "3 ok, 0 skipped" in res.stdout
    man = json.loads((out / "manifest.json").read_text())
    worker_pids = set(client.run(os.getpid).values())
    assert {r["pid"] for r in man["runs"]} <= worker_pids  # ran on the existing cluster's workers
    assert len(client.scheduler_info()["workers"]) == 2  # and left it running


def test_resume_skips_only_complete_runs_of_the_same_config(toy_files, tmp_path, client):
    path = toy_files("""
        base: base.yaml
        seeds: [0, 1, 2]
    """)
    plan = load_plan(path, TOY_BACKEND)
    out = tmp_path / "out"
    assert run_plan(plan, out, client, TOY_BACKEND, progress=False).counts["ok"] == 3
    a, b, _ = (run_dir(out, r) for r in plan.runs)
    s = json.loads((a / "summary.json").read_text())
    (a / "summary.json").write_text(json.dumps({**s, "config_hash": "0" * 64}))  # someone else's run
    (b / "summary.json").unlink()  # incomplete
    res = run_plan(plan, out, client, TOY_BACKEND, resume=True, progress=False)
    assert res.counts == {"ok": 2, "skipped": 1, "failed": 0}
    assert [r["status"] for r in res.records] == ["ok", "ok", "skipped"]
    assert json.loads((a / "summary.json").read_text())["config_hash"] == plan.runs[0].config_hash
