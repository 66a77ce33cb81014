"""`bench sweep`: throughput of 2 local workers over 1 on the same small sweep; `bench soak`: memory
growth and OpenGL contexts over many runs in one process (end of the file).

For each cluster size: start the LocalCluster (timed as start-up), run one warm-up run pinned to each
worker (builds its renderer; timed as warm-up), then `repeats` timed sweeps of the same `runs` runs,
each into a fresh folder. The steady-state throughput is runs / median sweep time; the speedup printed
last is the ratio of the steady-state throughputs. The cold ratio (start-up + warm-up + one sweep) is
printed beside it.
"""

from __future__ import annotations

import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from ssa_sim.sweep.backend import resolve_backend
from ssa_sim.sweep.cluster import WorkerSetup, start_local
from ssa_sim.sweep.execute import execute_run, run_plan
from ssa_sim.sweep.plan import expand
from ssa_sim.sweep.spec import load_sweep


def _measure(plan, warm_plan, backend, n_workers: int, repeats: int, tmp: Path) -> dict:
    t0 = time.perf_counter()
    cluster, client = start_local(n_workers)
    try:
        client.register_plugin(WorkerSetup(backend.warm))
        client.wait_for_workers(n_workers)
        t_start = time.perf_counter() - t0
        t1 = time.perf_counter()
        workers = list(client.scheduler_info()["workers"])
        futs = [
            client.submit(
                execute_run,
                backend.run,
                r.cfg,
                str(tmp / f"warm{n_workers}" / r.dir_name),
                None,
                workers=[w],
                allow_other_workers=False,
                pure=False,
            )  # fmt: skip
            for w, r in zip(workers, warm_plan.runs, strict=False)
        ]
        warm_res = client.gather(futs)
        if any(r["status"] != "ok" for r in warm_res):
            raise RuntimeError(f"warm-up run failed: {[r.get('error') for r in warm_res]}")
        t_warm = time.perf_counter() - t1
        times, cpu = [], []
        for k in range(repeats):
            res = run_plan(plan, tmp / f"w{n_workers}_r{k}", client, backend, progress=False)
            if res.failures:
                raise RuntimeError(f"bench run failed: {res.failures[0].get('error')}")
            times.append(res.wall_s)
            # Share of the workers' wall time the runs actually got a CPU: ~1 on a quiet machine.
            cpu.append(sum(r.get("cpu_s", 0.0) for r in res.records) / (res.wall_s * n_workers))
    finally:
        client.close()
        cluster.close()
    return {"startup_s": t_start, "warm_s": t_warm, "times": times, "median_s": statistics.median(times),
            "cpu_share": statistics.median(cpu)}  # fmt: skip


def bench_sweep(
    sweep_file: Path, *, runs: int, repeats: int, backend_name: str, duration_s: float | None
) -> int:
    backend = resolve_backend(backend_name)
    spec = load_sweep(sweep_file)
    if duration_s is not None:  # longer runs: the per-run set-up and Dask's overhead matter less
        spec = spec.model_copy(update={"set": {**spec.set, "duration_s": duration_s}})
    # The timed runs: the sweep's first cell with seeds 0..runs-1; warm-up runs use other seeds.
    timed = spec.model_copy(update={"seeds": list(range(runs))})
    warm = spec.model_copy(update={"seeds": [10_000, 10_001]})
    plan = expand(timed, sweep_file, backend)
    plan = type(plan)(plan.name, plan.source, plan.axes, plan.runs[:runs], plan.retries, plan.spec)
    warm_plan = expand(warm, sweep_file, backend)
    print(f"bench sweep: {sweep_file.name}, {len(plan.runs)} runs x {repeats} repeats per cluster size"
          + (f", duration_s={duration_s:g}" if duration_s is not None else ""))  # fmt: skip
    out = {}
    with tempfile.TemporaryDirectory(prefix="ssa_bench_sweep_") as tmp:
        for n in (1, 2):
            m = _measure(plan, warm_plan, backend, n, repeats, Path(tmp))
            out[n] = m
            thr = len(plan.runs) / m["median_s"]
            print(f"workers {n}: start-up {m['startup_s']:.2f} s, warm-up {m['warm_s']:.2f} s, sweeps "
                  f"{', '.join(f'{t:.2f}' for t in m['times'])} s -> median {m['median_s']:.2f} s, "
                  f"{thr:.3f} runs/s; runs had a CPU {100 * m['cpu_share']:.0f} % of the time")  # fmt: skip
    # Cold: runs done (warm-up ones included, one per worker) per second since the cluster was asked for.
    cold = {n: (len(plan.runs) + n) / (m["startup_s"] + m["warm_s"] + m["times"][0]) for n, m in out.items()}
    print(f"cold speedup (start-up + warm-up + first sweep included): {cold[2] / cold[1]:.2f}")
    print("steady-state speedup (warm workers, start-up excluded) follows")
    print(f"speedup {out[1]['median_s'] / out[2]['median_s']:.2f}")
    return 0


# ---------------------------------------------------------------------------------------------------------
# `bench soak`: many runs in one process, as a sweep worker does; memory growth and GL contexts.


def rss_mb() -> float:
    """Resident set size of this process in MB (10^6 bytes)."""
    import psutil

    return psutil.Process().memory_info().rss / 1e6


def open_gl_contexts() -> int:
    """Live OpenGL contexts pyrender holds in this process (EGL or OSMesa platforms with a context)."""
    import gc
    import sys

    base = sys.modules.get("pyrender.platforms.base")
    if base is None:
        return 0  # pyrender never imported: no context can exist
    n = 0
    for obj in gc.get_objects():
        if isinstance(obj, base.Platform):
            ctx = getattr(obj, "_egl_context", None) or getattr(obj, "_context", None)
            n += ctx is not None
    return n


def growth_per_run(rss: list[float]) -> float:
    """Least-squares slope of RSS (MB) against run index: robust to one noisy sample."""
    import numpy as np

    if len(rss) < 2:
        return 0.0
    x = np.arange(len(rss), dtype=float)
    return float(np.polyfit(x, np.asarray(rss, float), 1)[0])


def bench_soak(experiment: Path, *, runs: int, warmup: int, overrides: list[str], backend_name: str) -> int:
    """`warmup` + `runs` runs (seeds 0, 1, ...) through execute_run, the sweep's worker task, in this
    process; RSS after each (after a gc), the slope over the counted runs and the GL context count."""
    import gc

    backend = resolve_backend(backend_name)
    cfgs = [
        backend.load(experiment, [*overrides, f"seed={k}"]) for k in range(warmup + runs)
    ]  # all checked first
    print(f"bench soak: {experiment}, {warmup} warm-up + {runs} counted runs in process {os.getpid()}"
          + (f", {' '.join(overrides)}" if overrides else ""))  # fmt: skip
    rss: list[float] = []
    contexts: list[int] = []
    with tempfile.TemporaryDirectory(prefix="ssa_bench_soak_") as tmp:
        for k, cfg in enumerate(cfgs):
            folder = Path(tmp) / f"run{k:03d}"
            res = execute_run(backend.run, cfg, str(folder), None)
            if res["status"] != "ok":
                raise RuntimeError(f"soak run {k} failed: {res.get('error')}")
            shutil.rmtree(folder)  # disk stays flat; the files are not what is measured
            gc.collect()
            mb, ctx = rss_mb(), open_gl_contexts()
            counted = k >= warmup
            if counted:
                rss.append(mb)
                contexts.append(ctx)
            print(f"run {k + 1:3d}{'' if counted else ' (warm-up)'}: {res['elapsed_s']:.2f} s, "
                  f"rss {mb:.1f} MB, gl_contexts {ctx}")  # fmt: skip
    if rss:
        print(
            f"rss first {rss[0]:.1f} MB, last {rss[-1]:.1f} MB, "
            f"(last - first) / (runs - 1) = {(rss[-1] - rss[0]) / max(1, len(rss) - 1):.3f} MB"
        )
        print(f"gl_contexts min {min(contexts)} max {max(contexts)} (one per process expected)")
    print(f"gl_contexts_open {contexts[-1] if contexts else open_gl_contexts()}")
    print(f"rss_growth_mb_per_run {growth_per_run(rss):.3f}")
    return 0
