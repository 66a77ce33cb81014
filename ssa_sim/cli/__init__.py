"""Command-line entry point: `python -m ssa_sim COMMAND ...`.

Each module of this package offers the commands of one subsystem: `register(subparsers)` (top-level
commands) and optionally `register_bench(bench_subparsers)` (benchmarks under `bench`). Handlers are set
with `parser.set_defaults(func=...)`, take the parsed args and return an exit status.

Start-up: the tables COMMANDS and BENCHES below name each command's module and its one-line help, so the
parser is built without importing any subsystem; only the module of the command being run (or asked for
`--help`) is imported. tests/cli/test_lazy_cli.py checks that the tables match what the modules register.

Exit statuses (docs/exit_status.md): 0 ok, 1 a run or a sweep run failed, 2 bad input, 130 SIGINT,
143 SIGTERM.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys

# Rendering defaults to EGL (Mesa llvmpipe on CPU-only machines); must be set before any OpenGL import.
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from ssa_sim.atomic import install_signal_handlers  # noqa: E402
from ssa_sim.errors import InputError, Interrupted  # noqa: E402

# command -> (module whose register() adds it, the help line it gives)
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("ssa_sim.cli.sim", "run one experiment; writes results/<name>/ (or --out)"),
    "sweep": ("ssa_sim.cli.sweep",
              "run a grid of experiments (vehicle x condition x path x seeds x parameters) on Dask"),
    "view": ("ssa_sim.cli.render", "render one onboard-camera frame of a world (and its sky mask)"),
    "flythrough": ("ssa_sim.cli.render",
                   "render a short fly-through of a world to an MP4 and a few PNGs"),
    "render-set": ("ssa_sim.cli.render",
                   "labelled frames from random flyable poses, as a mask folder (images/, masks/)"),
    "compare-sets": ("ssa_sim.cli.render", "realism score: feature distance between two mask folders"),
    "eval-seg": ("ssa_sim.cli.vision", "score sky segmenters (trees and baselines) on a mask folder"),
    "train-tree": ("ssa_sim.cli.vision", "train the J48-style sky trees from labelled photographs"),
    "export-c": ("ssa_sim.cli.vision", "write the portable C99 segmenter (tree + its features)"),
}  # fmt: skip

# bench name -> (module whose register_bench() adds it, the help line it gives)
BENCHES: dict[str, tuple[str, str]] = {
    "render": ("ssa_sim.cli.render", "camera frames/s (image + sky mask) along a path over a world"),
    "collide": ("ssa_sim.cli.render",
                "world collision queries: microseconds per swept-sphere query"),
    "camera": ("ssa_sim.cli.render", "post-render camera model: ms per 160x120 frame (rendered frames)"),
    "dynamics": ("ssa_sim.cli.vehicles", "JSBSim fixed wing + autopilot (and helicopter) steps per second"),
    "estimator": ("ssa_sim.cli.estimation",
                  "fly a scripted pattern on the estimate; ends with 'attitude_rms_deg <value>'"),
    "segment": ("ssa_sim.cli.vision", "sky segmentation frames/s at 160x120 (features included)"),
    "ssa": ("ssa_sim.cli.ssa", "per-frame cost of horizon binning, filtering and policy"),
    "loop": ("ssa_sim.cli.sim", "real-time factor of the closed loop; ends with 'rtf <median>'"),
    "env": ("ssa_sim.cli.envs",
            "Gymnasium env steps/s (SSA baseline agent) beside run's frames/s; ends with 'env_steps_per_s <median>'"),
    "sweep": ("ssa_sim.cli.sweep",
              "throughput of a 2-worker LocalCluster over a 1-worker one on the same small sweep"),
    "soak": ("ssa_sim.cli.sweep",
             "N short runs in one process: resident memory growth per run and open GL contexts"),
}  # fmt: skip

INTERRUPT_STATUSES = (128 + 2, 128 + 15)  # SIGINT, SIGTERM

BENCH_HELP = "benchmarks; each ends with one line '<metric> <value>'"


def _positionals(argv: list[str]) -> list[str]:
    """The tokens that are not options (the top level has only flag options, so none takes a value)."""
    return [a for a in argv if not a.startswith("-")]


def _placeholder(sub, name: str, help_text: str) -> None:
    """A subcommand whose module is not imported; parsing selects it only when the guess in
    build_parser missed (main then rebuilds with every module)."""
    p = sub.add_parser(name, help=help_text, add_help=False)
    p.add_argument("rest", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    p.set_defaults(func=None, _lazy=name)


class _VersionAction(argparse.Action):
    """--version: reads the commit only when asked (git is not started for every command)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from ssa_sim.provenance import commit, version

        print(f"ssa_sim {version()} (commit {commit() or 'unknown'})")
        parser.exit()


def build_parser(argv: list[str] | None = None, *, full: bool = False) -> argparse.ArgumentParser:
    """The parser for `argv`: only the module of the command it names is imported (all with `full`)."""
    parser = argparse.ArgumentParser(
        prog="python -m ssa_sim",
        description="Sky Segmentation Approach (SSA) obstacle-avoidance testbed.",
        epilog="exit status: 0 ok, 1 some run failed, 2 bad input (one 'error:' line), "
        "130 interrupted (SIGINT), 143 terminated (SIGTERM); see docs/exit_status.md",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    parser.add_argument(
        "-V", "--version", action=_VersionAction, help="print the version and commit, and exit"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    words = _positionals(list(sys.argv[1:] if argv is None else argv))
    cmd = words[0] if words else None
    bench_name = words[1] if cmd == "bench" and len(words) > 1 else None

    wanted = {m for m, _ in COMMANDS.values()} if full else set()
    if cmd in COMMANDS:
        wanted.add(COMMANDS[cmd][0])
    for mod_name in dict.fromkeys(m for m, _ in COMMANDS.values()):  # table order, once per module
        if mod_name in wanted:
            mod = importlib.import_module(mod_name)
            mod.register(sub)
    for name, (_, help_text) in COMMANDS.items():
        if name not in sub.choices:
            _placeholder(sub, name, help_text)
    bench = sub.add_parser("bench", help=BENCH_HELP)
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH")
    bench.set_defaults(func=lambda args: (bench.print_help(), 2)[1])
    wanted_b = {m for m, _ in BENCHES.values()} if full else set()
    if bench_name in BENCHES:
        wanted_b.add(BENCHES[bench_name][0])
    for mod_name in dict.fromkeys(m for m, _ in BENCHES.values()):
        if mod_name in wanted_b:
            importlib.import_module(mod_name).register_bench(bench_sub)
    for name, (_, help_text) in BENCHES.items():
        if name not in bench_sub.choices:
            _placeholder(bench_sub, name, help_text)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    install_signal_handlers()  # SIGINT / SIGTERM raise Interrupted: atomic folders clean up, exit 130 / 143
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
        if getattr(args, "_lazy", None):  # an option before the command fooled the guess: import all
            parser = build_parser(argv, full=True)
            args = parser.parse_args(argv)
            if getattr(args, "_lazy", None):
                raise RuntimeError(f"cli table names {args._lazy!r} but no module registers it")
        logging.basicConfig(
            level=logging.DEBUG if args.verbose else logging.INFO,
            format="%(levelname)s %(name)s: %(message)s",
        )
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"error: {exc.one_line()}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        signum = exc.signum if isinstance(exc, Interrupted) else 2
        print(f"interrupted ({Interrupted.signal_name(signum)}): finished results kept, "
              "nothing half-written left", file=sys.stderr)  # fmt: skip
        return 128 + signum
    except BrokenPipeError:  # stdout's reader went away (`--dry-run | head`): stop as a shell tool does
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so the exit flush cannot raise again
        return 141


if __name__ == "__main__":
    raise SystemExit(main())
