"""Commands: `run EXPERIMENT` and `bench loop EXPERIMENT`."""

from __future__ import annotations

import argparse
from pathlib import Path


def _add_experiment_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("experiment", type=Path, help="experiment YAML (e.g. experiments/simple_path.yaml)")
    p.add_argument("--seed", type=int, default=None, help="override the experiment's seed")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a field, e.g. --set condition=no_state --set ssa.tau_b_px=40 (repeatable)",
    )
    p.add_argument("--duration", type=float, default=None, metavar="S", help="simulated seconds (duration_s)")


FIGURE_FORMATS = ("pdf", "svg")  # besides the PNG, always written


def add_figures_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--figures", default=None, metavar="pdf|svg",
                   help="also write the figures in this format (or both, 'pdf,svg'), beside the PNGs")  # fmt: skip


def figure_formats(text: str | None) -> tuple[str, ...]:
    """("png", ...) from a --figures value such as "pdf" or "pdf,svg"; a bad one raises InputError."""
    fmts = [f.strip().lower() for f in (text or "").split(",") if f.strip()]
    bad = [f for f in fmts if f not in ("png", *FIGURE_FORMATS)]
    if bad or (text is not None and not fmts):
        from ssa_sim.errors import InputError

        raise InputError(
            "--figures", None, f"unknown format {', '.join(bad) or repr(text)}: choose pdf or svg"
        )
    return tuple(dict.fromkeys(("png", *fmts)))


def register(sub) -> None:
    p = sub.add_parser("run", help="run one experiment; writes results/<name>/ (or --out)")
    _add_experiment_args(p)
    p.add_argument("--out", type=Path, default=None, help="results folder (default results/<name>)")
    p.add_argument(
        "--video", action="store_true", help="also write onboard.mp4 (camera | segmentation | bins)"
    )
    add_figures_arg(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)


def register_bench(bench_sub) -> None:
    p = bench_sub.add_parser("loop", help="real-time factor of the closed loop; ends with 'rtf <median>'")
    _add_experiment_args(p)
    p.add_argument("--repeats", type=int, default=3, help="runs (the median is reported)")
    p.add_argument("--profile", action="store_true", help="print the cProfile top functions of one run")
    p.set_defaults(func=_bench)


def _overrides(args) -> list[str]:
    ov = list(args.overrides)
    if args.seed is not None:
        ov.append(f"seed={args.seed}")
    if args.duration is not None:
        if not args.duration > 0:
            from ssa_sim.errors import ConfigError

            raise ConfigError("--duration", None, "must be positive")
        ov.append(f"duration_s={args.duration}")
    return ov


def _run(args) -> int:
    from ssa_sim.sim.experiment import load_experiment
    from ssa_sim.sim.run import run_experiment

    ov = _overrides(args)
    if args.figures is not None:  # after --set: the flag wins over output.figures
        ov.append(f"output.figures=[{', '.join(figure_formats(args.figures))}]")
    cfg = load_experiment(args.experiment, ov)
    out = args.out if args.out is not None else Path("results") / cfg.name
    summary = run_experiment(cfg, out, video=args.video, progress=not args.no_progress)
    print(
        f"{cfg.name}: {summary['crashes']} crashes, height {summary['height_mean_m']:.1f} m "
        f"(std {summary['height_std_m']:.2f}), waypoints {summary['waypoints_reached']}/{summary['waypoints_total']}"
        f"{' (completed)' if summary['completed'] else ''}, {summary['sim_time_s']:.0f} s simulated, "
        f"rtf {summary['rtf']:.1f}"
    )
    print(f"results in {out}/")
    return 0


def _bench(args) -> int:
    import statistics

    from ssa_sim.sim.core import Simulation
    from ssa_sim.sim.experiment import load_experiment
    from ssa_sim.sim.observers import StageTimer

    ov = _overrides(args)
    if args.duration is None:
        ov.append("duration_s=60")
    ov.append("stop.on_complete=false")
    cfg = load_experiment(args.experiment, ov)
    rtfs, splits = [], []
    for i in range(max(1, args.repeats) + (1 if args.profile else 0)):
        if args.profile and i == 0:
            import cProfile
            import pstats

            prof = cProfile.Profile()
            prof.enable()
            res = Simulation(cfg).run()
            prof.disable()
            pstats.Stats(prof).sort_stats("tottime").print_stats(25)
            print(
                f"profiled run: {res.sim_time_s:.1f} s simulated in {res.wall_time_s:.2f} s wall (not counted)"
            )
            continue
        timer = StageTimer()
        res = Simulation(cfg, observers=[timer]).run()  # renderer and segmenter are cached after the first
        rtf = res.sim_time_s / res.wall_time_s
        rtfs.append(rtf)
        splits.append(timer.seconds)
        per_frame = {k: 1e3 * v / max(1, res.camera_frames) for k, v in timer.seconds.items()}
        print(f"run {len(rtfs)}: {res.sim_time_s:.1f} s simulated in {res.wall_time_s:.2f} s wall, rtf {rtf:.2f}, "
              f"{res.camera_frames} camera frames; ms per frame: "
              + ", ".join(f"{k} {v:.3f}" for k, v in per_frame.items()))  # fmt: skip
    k = rtfs.index(statistics.median(rtfs)) if len(rtfs) % 2 else 0
    total = sum(splits[k].values())
    print("split of the median run (share of the timed loop): "
          + ", ".join(f"{name} {100 * sec / total:.1f} %" for name, sec in splits[k].items()))  # fmt: skip
    print(f"rtf {statistics.median(rtfs):.2f}")
    return 0
