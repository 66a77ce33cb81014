"""Commands: `sweep SWEEP.yaml` (grids of runs on Dask), `bench sweep` (2-worker over 1-worker speedup)
and `bench soak` (memory growth over many runs in one process)."""

from __future__ import annotations

import argparse
import logging
import os
from pathlib import Path

from ssa_sim.config import DATA_ROOT, shipped_path
from ssa_sim.sweep.backend import DEFAULT_BACKEND

DEFAULT_SMOKE = DATA_ROOT / "experiments" / "sweeps" / "smoke.yaml"
DEFAULT_SOAK = DATA_ROOT / "experiments" / "simple_path.yaml"


def register(sub) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a grid of experiments (vehicle x condition x path x seeds x parameters) on Dask",
        description="Expand SWEEP.yaml into runs (all validated before any starts), run them on a local "
        "Dask cluster (default) or an existing one (--scheduler), then write table.csv, table.md "
        "and plots into the output folder. Exit status 0: every run ok; 1: some runs failed (listed "
        "in manifest.json); 2: bad input, nothing ran.",
    )
    p.add_argument("sweep_file", metavar="SWEEP.yaml", type=Path)
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: CPU count, at most the number of runs)")  # fmt: skip
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="use an existing Dask cluster instead of starting a local one")  # fmt: skip
    p.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                   help="seconds to wait for --scheduler (default 10)")  # fmt: skip
    p.add_argument("--out", type=Path, default=None, help="output folder (default results/sweeps/<name>)")
    p.add_argument("--resume", action="store_true", help="skip runs already complete in the output folder")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a field in every run (after the sweep's own `set`), e.g. duration_s=60")  # fmt: skip
    p.add_argument("--seeds", default=None, metavar="LIST", help="replace the sweep's seeds, e.g. 0,1,2")
    p.add_argument("--cells", default=None, metavar="PATTERNS",
                   help="run only the cells matching these comma-separated patterns, e.g. 'helicopter-*,*-simple'; "
                        "the others keep their finished runs in the table")  # fmt: skip
    p.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    p.add_argument("--no-plots", action="store_true", help="tables only")
    p.add_argument("--figures", default=None, metavar="pdf|svg",
                   help="also write the plots in this format (or both, 'pdf,svg'), beside the PNGs")  # fmt: skip
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--backend", default=DEFAULT_BACKEND, help=argparse.SUPPRESS)  # tests: the toy backend
    p.set_defaults(func=_sweep)


def register_bench(bench_sub) -> None:
    p = bench_sub.add_parser(
        "sweep",
        help="throughput of a 2-worker LocalCluster over a 1-worker one on the same small sweep",
        description="Runs the same small sweep (experiments/sweeps/smoke.yaml with --runs seeds) on a "
        "1-worker and a 2-worker LocalCluster, each time into a fresh folder. Cluster start-up and "
        "a warm-up run per worker are excluded from the timed part (steady state); the cold figure "
        "with them included is printed too. Ends with 'speedup <steady-state value>'.",
    )
    p.add_argument("--runs", type=int, default=4, help="runs per timed sweep (default 4)")
    p.add_argument("--repeats", type=int, default=3, help="timed sweeps per cluster; the median counts")
    p.add_argument("--duration", type=float, default=20.0, metavar="S",
                   help="simulated seconds per run (default 20)")  # fmt: skip
    p.add_argument("--sweep-file", type=Path, default=DEFAULT_SMOKE, help=argparse.SUPPRESS)
    p.add_argument("--backend", default=DEFAULT_BACKEND, help=argparse.SUPPRESS)
    p.set_defaults(func=_bench)

    s = bench_sub.add_parser(
        "soak",
        help="N short runs in one process: resident memory growth per run and open GL contexts",
        description="Runs EXPERIMENT --warmup + --runs times (seeds 0, 1, ...) in this one process through "
        "the sweep's worker task, as a sweep worker does, each into a temporary folder; prints the "
        "resident memory (after a garbage collection) and the open OpenGL contexts after each run. "
        "Ends with 'rss_growth_mb_per_run <least-squares slope over the counted runs, MB per run>'.",
    )
    s.add_argument("experiment", nargs="?", type=Path, default=DEFAULT_SOAK,
                   help="experiment YAML (default experiments/simple_path.yaml)")  # fmt: skip
    s.add_argument("--runs", type=int, default=20, help="counted runs (default 20)")
    s.add_argument("--warmup", type=int, default=2,
                   help="runs first, not counted: caches, renderer, JIT-like first-use costs (default 2)")  # fmt: skip
    s.add_argument("--duration", type=float, default=10.0, metavar="S",
                   help="simulated seconds per run (default 10)")  # fmt: skip
    s.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a field in every run")  # fmt: skip
    s.add_argument("--backend", default=DEFAULT_BACKEND, help=argparse.SUPPRESS)
    s.set_defaults(func=_bench_soak)


def _quiet_dask(verbose: bool) -> None:
    """Dask logs every scheduler event at INFO; keep its warnings (a worker died) unless -v."""
    import logging

    if not verbose:
        logging.getLogger("distributed").setLevel(logging.WARNING)


def _with_cli_overrides(spec, args):
    """The sweep spec with --set (merged into `set`) and --seeds (replacing `seeds`) applied."""
    import yaml

    from ssa_sim.errors import InputError

    update = {}
    if args.overrides:
        extra = {}
        for item in args.overrides:
            key, sep, text = item.partition("=")
            if not sep or not key.strip():
                raise InputError("--set", item, "expected KEY=VALUE")
            try:
                extra[key.strip()] = yaml.safe_load(text)
            except yaml.YAMLError:
                raise InputError("--set", key, f"cannot parse value {text!r}") from None
        update["set"] = {**spec.set, **extra}
    if args.seeds is not None:
        try:
            update["seeds"] = [int(x) for x in args.seeds.split(",") if x.strip()]
        except ValueError:
            raise InputError(
                "--seeds", None, f"expected a comma-separated list of integers, got {args.seeds!r}"
            ) from None
        if not update["seeds"] or len(set(update["seeds"])) != len(update["seeds"]):
            raise InputError("--seeds", None, "empty grid: no seeds, or seeds repeat")
        from ssa_sim.sweep.spec import MAX_SEED

        bad = [k for k in update["seeds"] if not 0 <= k <= MAX_SEED]
        if bad:
            raise InputError("--seeds", None, f"seeds must be in [0, 2**63 - 1], got {bad[0]}")
    return spec.model_copy(update=update) if update else spec


def _selected_cells(plan, patterns: str | None) -> set[str] | None:
    """The cells of `plan` matching any of the comma-separated fnmatch `patterns` (None: all)."""
    import fnmatch

    from ssa_sim.errors import InputError

    if patterns is None:
        return None
    pats = [p.strip() for p in patterns.split(",") if p.strip()]
    chosen = {c for c in plan.cells() if any(fnmatch.fnmatchcase(c, p) for p in pats)}
    if not chosen:
        names = ", ".join(plan.cells())
        raise InputError("--cells", None, f"no cell matches {patterns!r}; the cells are {names}")
    return chosen


def _sweep(args) -> int:
    from ssa_sim.cli.sim import figure_formats
    from ssa_sim.errors import InputError
    from ssa_sim.sweep.aggregate import aggregate
    from ssa_sim.sweep.backend import resolve_backend
    from ssa_sim.sweep.cluster import WorkerSetup, check_address, connect, start_local, stop_local_workers
    from ssa_sim.sweep.execute import remove_stale_temporaries, run_plan
    from ssa_sim.sweep.plan import expand
    from ssa_sim.sweep.spec import load_sweep

    if args.scheduler:
        check_address(args.scheduler)  # a typo fails before the (slower) expansion
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers", None, f"need at least one worker (got {args.workers})")
    figures = figure_formats(args.figures)
    _quiet_dask(args.verbose)
    backend = resolve_backend(args.backend)
    source = shipped_path(args.sweep_file)  # a shipped sweep is found from any folder
    spec = _with_cli_overrides(load_sweep(source), args)
    plan = expand(spec, source, backend)
    # Absolute: workers (possibly on other hosts, sharing the file system) write the run folders.
    out = (args.out or Path("results") / "sweeps" / plan.name).resolve()
    cells = _selected_cells(plan, args.cells)
    n_sel = len(plan.runs) if cells is None else sum(r.cell in cells for r in plan.runs)
    chosen = "" if cells is None else f" (--cells: {len(cells)} of them, {n_sel} runs)"
    print(f"sweep {plan.name}: {len(plan.cells())} cells, {len(plan.runs)} runs{chosen} -> {out}")
    if args.dry_run:
        for r in plan.runs:
            if cells is None or r.cell in cells:
                print(f"  {r.dir_name}  {r.base}  {' '.join(r.overrides)}")
        return 0
    cluster = None
    if args.scheduler:
        client = connect(args.scheduler, args.connect_timeout)
    else:
        n = args.workers or max(1, min(os.cpu_count() or 1, len(plan.runs)))
        cluster, client = start_local(n)

    def on_interrupt() -> None:
        """Interrupted: local workers die now (not after their runs), before they log cancellations."""
        if cluster is not None:
            logging.getLogger("distributed").setLevel(logging.CRITICAL)
            stop_local_workers(cluster)

    interrupted = False
    try:
        client.register_plugin(WorkerSetup(backend.warm))
        result = run_plan(plan, out, client, backend, resume=args.resume, progress=not args.no_progress,
                          on_interrupt=on_interrupt, cells=cells)  # fmt: skip
    except BaseException:
        interrupted = True
        raise
    finally:
        client.close(timeout=2 if interrupted else None)
        if cluster is not None:
            cluster.close(timeout=2 if interrupted else None)
            if interrupted:  # the killed workers' half-written run folders; finished runs stay
                remove_stale_temporaries(out)
    aggregate(out, plots=not args.no_plots, figures=figures)
    c = result.counts
    rest = f", {c['not_selected']} not selected" if "not_selected" in c else ""
    print(f"runs: {c['ok']} ok, {c['skipped']} skipped (complete), {c['failed']} failed{rest}; "
          f"{result.wall_s:.1f} s")  # fmt: skip
    for f in result.failures:
        print(f"failed: {f['dir']}: {f.get('error', '')}")
    print(f"table: {out / 'table.md'}")
    return 1 if result.failures else 0


def _bench(args) -> int:
    from ssa_sim.sweep.bench import bench_sweep

    _quiet_dask(args.verbose)
    if args.runs < 2 or args.repeats < 1 or not args.duration > 0:
        from ssa_sim.errors import InputError

        raise InputError("bench sweep", None, "need --runs >= 2, --repeats >= 1 and --duration > 0")
    return bench_sweep(args.sweep_file, runs=args.runs, repeats=args.repeats, backend_name=args.backend,
                       duration_s=args.duration)  # fmt: skip


def _bench_soak(args) -> int:
    from ssa_sim.errors import InputError
    from ssa_sim.sweep.bench import bench_soak

    if args.runs < 2:
        raise InputError("--runs", None, f"need at least 2 counted runs for a growth rate (got {args.runs})")
    if args.warmup < 0:
        raise InputError("--warmup", None, f"must be >= 0 (got {args.warmup})")
    if not 0 < args.duration < 1e6:
        raise InputError("--duration", None, f"must be a positive number of seconds (got {args.duration})")
    if not args.verbose:  # one line per run is the soak's own; the run's INFO summary repeats it
        logging.getLogger("ssa_sim.sim").setLevel(logging.WARNING)
    overrides = [*args.overrides, f"duration_s={args.duration}"]
    return bench_soak(args.experiment, runs=args.runs, warmup=args.warmup, overrides=overrides,
                      backend_name=args.backend)  # fmt: skip
