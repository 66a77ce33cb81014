"""Run a SweepPlan on a Dask client: one task per run, each writing DIR/runs/<cell>-seed<k>_<hash12>/.

- A run is complete when its folder holds a readable summary.json (written last, atomically, by the
  run); `resume=True` skips complete runs, so an interrupted sweep only runs what is missing.
- A run that raises is caught on the worker: its folder gets error.txt (traceback) and config.yaml
  instead, the manifest lists it under `failures`, and the sweep goes on.
- A run whose worker process dies is rescheduled by the Dask scheduler (up to `allowed-failures`
  deaths, see cluster.py); after that (KilledWorker) the sweep resubmits it up to `retries` times
  (sweep file), and only then records it as failed like a run that raised.
- DIR/manifest.json lists every run with its status; it is rewritten atomically as the sweep goes.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import socket
import time
import traceback
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from tqdm import tqdm

from ssa_sim.atomic import atomic_dir, raise_if_interrupted, write_text
from ssa_sim.provenance import provenance
from ssa_sim.sweep.backend import Backend
from ssa_sim.sweep.plan import RunSpec, SweepPlan
from ssa_sim.sweep.spec import anchored

log = logging.getLogger(__name__)

SUMMARY = "summary.json"
ERROR = "error.txt"
REQUIRED_SUMMARY_KEYS = ("crashes", "height_mean_m", "height_std_m")
MANIFEST_EVERY_S = 5.0  # rewrite manifest.json at most this often while runs complete


def run_dir(out_dir: Path, run: RunSpec) -> Path:
    return Path(out_dir) / "runs" / run.dir_name


def read_summary(folder: Path, config_hash: str | None = None) -> dict | None:
    """The run's summary when `folder` holds a complete run (of `config_hash`, when given and the
    summary records one), else None."""
    try:
        data = json.loads((Path(folder) / SUMMARY).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or any(k not in data for k in REQUIRED_SUMMARY_KEYS):
        return None
    recorded = data.get("config_hash")
    if config_hash is not None and isinstance(recorded, str) and recorded != config_hash:
        return None  # a folder of another configuration (renamed or copied by hand)
    return data


def _write_failure(folder: Path, error_text: str, cfg_dict: dict | None) -> None:
    with atomic_dir(folder) as tmp:
        (tmp / ERROR).write_text(error_text, encoding="utf-8")
        if cfg_dict is not None:
            (tmp / "config.yaml").write_text(yaml.safe_dump(cfg_dict, sort_keys=False), encoding="utf-8")


def execute_run(run_fn, cfg: Any, folder: str, cfg_dict: dict | None) -> dict:
    """The Dask task (runs on a worker): one run into `folder`; never raises for a failing run.

    Returns {"status": "ok"|"failed", "summary"|"error", "pid", "host", "elapsed_s"[, "cpu_s"]}.
    """
    out = Path(folder)
    if out.exists() and read_summary(out) is None:
        shutil.rmtree(out)  # an earlier failure or a half-finished foreign folder: start clean
    for stale in out.parent.glob(f".{out.name}.*.tmp"):  # left by an attempt whose worker was killed
        shutil.rmtree(stale, ignore_errors=True)
    info = {"pid": os.getpid(), "host": socket.gethostname()}
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        summary = run_fn(cfg, out, video=False, progress=False)
        if read_summary(out) is None:
            raise RuntimeError(f"the run returned but {out / SUMMARY} is missing or incomplete")
    except Exception as exc:  # a failing run is a result, not the end of the sweep
        text = traceback.format_exc()
        _write_failure(out, text, cfg_dict)
        line = f"{type(exc).__name__}: {exc}".splitlines()[0]
        return {"status": "failed", "error": line, "elapsed_s": time.perf_counter() - t0, **info}
    # cpu_s / elapsed_s near 1: the run had its core; well below 1: it waited for a busy machine.
    cpu = time.process_time() - c0
    return {"status": "ok", "summary": summary, "elapsed_s": time.perf_counter() - t0, "cpu_s": cpu, **info}


@dataclass
class SweepResult:
    """What happened to each run: `records` (manifest entries in plan order) and counts."""

    out_dir: Path
    records: list[dict]
    wall_s: float = 0.0
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def failures(self) -> list[dict]:
        return [r for r in self.records if r["status"] == "failed"]


def _record(run: RunSpec, status: str) -> dict:
    return {
        "name": run.name,
        "cell": run.cell,
        "levels": dict(run.levels),
        "seed": run.seed,
        "dir": f"runs/{run.dir_name}",
        "config_hash": run.config_hash,
        "base": str(run.base),
        "overrides": list(run.overrides),
        "status": status,
    }


def write_manifest(out_dir: Path, plan: SweepPlan, records: list[dict], **extra: Any) -> None:
    counts = {
        s: sum(r["status"] == s for r in records)
        for s in ("ok", "skipped", "failed", "pending", "cancelled", "not_selected")
    }
    doc = {
        **provenance(),
        "sweep": plan.name,
        "source": str(plan.source),
        "axes": list(plan.axes),
        "n_runs": len(records),
        "counts": counts,
        **extra,
        "failures": [
            {"name": r["name"], "dir": r["dir"], "error": r.get("error", "")}
            for r in records
            if r["status"] == "failed"
        ],
        "runs": records,
    }
    write_text(Path(out_dir) / "manifest.json", json.dumps(doc, indent=1, default=str) + "\n")


def write_effective_sweep(out_dir: Path, plan: SweepPlan) -> Path:
    """OUT/sweep.yaml: the sweep as run (command-line --set/--seeds applied), its experiment paths made
    absolute so that `sweep OUT/sweep.yaml` expands to the same runs."""
    effective = yaml.safe_dump(anchored(plan.spec, plan.source).model_dump(mode="json"), sort_keys=False)
    path = Path(out_dir) / "sweep.yaml"
    write_text(path, f"# effective sweep; source: {plan.source.resolve()}\n{effective}")
    return path


def run_plan(
    plan: SweepPlan,
    out_dir: str | Path,
    client,
    backend: Backend,
    *,
    resume: bool = False,
    progress: bool = True,
    on_interrupt=None,
    cells: set[str] | None = None,
) -> SweepResult:
    """Run every run of `plan` on `client`'s cluster; returns when all are done (ok or failed).

    On KeyboardInterrupt (or any exception) `on_interrupt()` is called first (the CLI kills local
    workers there, before they log the cancellations), the outstanding tasks are cancelled, the
    manifest says which runs were cancelled, and the exception propagates; finished runs stay on disk
    for `resume`. `cells`: run only these cells; the others stay in the manifest (and the table) as
    they are on disk: "skipped" if complete, else "not_selected".
    """
    from distributed import as_completed

    out_dir = Path(out_dir)
    (out_dir / "runs").mkdir(parents=True, exist_ok=True)
    write_effective_sweep(out_dir, plan)
    t0 = time.perf_counter()
    records = [_record(r, "pending") for r in plan.runs]
    todo: list[int] = []
    for i, run in enumerate(plan.runs):
        selected = cells is None or run.cell in cells
        if (resume or not selected) and read_summary(run_dir(out_dir, run), run.config_hash) is not None:
            records[i]["status"] = "skipped"  # complete from an earlier sweep: same config hash
        elif not selected:
            records[i]["status"] = "not_selected"
        else:
            todo.append(i)
    n_skip = sum(r["status"] == "skipped" for r in records)
    if n_skip:
        log.info("resume: %d of %d runs already complete, %d to run", n_skip, len(plan.runs), len(todo))
    write_manifest(out_dir, plan, records)

    token = uuid.uuid4().hex[:8]
    futures: dict = {}
    tries = dict.fromkeys(todo, 0)

    def submit(i: int):
        run = plan.runs[i]
        fut = client.submit(
            execute_run, backend.run, run.cfg, str(run_dir(out_dir, run)), backend.to_dict(run.cfg),
            key=f"ssa-run-{run.dir_name}-{token}-{tries[i]}", pure=False,
        )  # fmt: skip
        futures[fut] = i
        return fut

    for i in todo:
        submit(i)
    bar = tqdm(
        total=len(todo), unit="run", desc=f"sweep {plan.name}", disable=not progress, dynamic_ncols=True
    )
    n_failed = 0
    last_write = time.perf_counter()
    try:
        ac = as_completed(list(futures), loop=client.loop)
        for fut in ac:
            raise_if_interrupted()  # a signal a library swallowed ends the sweep at the next run
            i = futures[fut]
            rec = records[i]
            try:
                res = fut.result()
            except Exception as exc:  # the task itself did not finish: its workers died (KilledWorker)...
                line = f"{type(exc).__name__}: {exc}".splitlines()[0]
                fut.release()
                # Dask's own `retries=` does not cover dead workers (only exceptions a task raises), and
                # a worker's death also counts against the runs queued behind it: resubmit, fresh count.
                if tries[i] < plan.retries:
                    tries[i] += 1
                    log.warning("run %s: %s; resubmitting (%d/%d)", rec["name"], line, tries[i], plan.retries)
                    ac.add(submit(i))
                    continue
                _write_failure(run_dir(out_dir, plan.runs[i]), line + "\n", backend.to_dict(plan.runs[i].cfg))
                res = {"status": "failed", "error": line}
            rec.update(res)
            rec["resubmissions"] = tries[i]
            if rec["status"] == "failed":
                n_failed += 1
                log.warning("run %s failed: %s", rec["name"], rec.get("error"))
                bar.set_postfix(failed=n_failed)
            bar.update(1)
            fut.release()
            if time.perf_counter() - last_write > MANIFEST_EVERY_S:  # a killed client still leaves a trace
                write_manifest(out_dir, plan, records)
                last_write = time.perf_counter()
    except BaseException:
        if on_interrupt is not None:
            on_interrupt()
        for fut, i in futures.items():
            if records[i]["status"] == "pending":
                fut.cancel()
                # A run can finish on disk between the interrupt and its worker's stop: then it is done.
                done = read_summary(run_dir(out_dir, plan.runs[i]), plan.runs[i].config_hash) is not None
                records[i]["status"] = "ok" if done else "cancelled"
        write_manifest(out_dir, plan, records, interrupted=True)
        raise
    finally:
        bar.close()
    result = SweepResult(out_dir, records, wall_s=time.perf_counter() - t0)
    write_manifest(out_dir, plan, records, wall_s=result.wall_s)
    result.counts = {s: sum(r["status"] == s for r in records) for s in ("ok", "skipped", "failed")}
    if cells is not None:
        result.counts["not_selected"] = sum(r["status"] == "not_selected" for r in records)
    return result


def remove_stale_temporaries(out_dir: str | Path) -> list[Path]:
    """Remove the temporary run folders (.NAME.*.tmp / .NAME.*.old) under out_dir/runs. Only safe when no
    worker can still be writing them (the local cluster is gone)."""
    removed = []
    runs = Path(out_dir) / "runs"
    for pattern in (".*.tmp", ".*.old"):
        for p in runs.glob(pattern):
            if p.is_dir():
                shutil.rmtree(p, ignore_errors=True)
            else:
                p.unlink(missing_ok=True)
            removed.append(p)
    return removed
