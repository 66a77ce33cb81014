"""Command-line entry point: `python -m ssa_sim COMMAND ...`.

Each subpackage that offers commands has a `commands.py` with `register(subparsers)` (top-level
commands) and optionally `register_bench(bench_subparsers)` (benchmarks under `bench`). Handlers are set
with `parser.set_defaults(func=...)`, take the parsed args and return an exit status. Heavy imports
happen inside the handlers so that `--help` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys

# Rendering defaults to EGL (Mesa llvmpipe on CPU-only machines); must be set before any OpenGL import.
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from ssa_sim.errors import InputError  # noqa: E402

COMMAND_MODULES = [
    "ssa_sim.render.commands",  # view, bench render
    "ssa_sim.vehicles.commands",  # bench dynamics
    "ssa_sim.estimation.commands",  # bench estimator
    "ssa_sim.vision.commands",  # eval-seg, train-tree, bench segment
    "ssa_sim.ssa.commands",  # bench ssa
    "ssa_sim.sim.commands",  # run, bench loop
    "ssa_sim.sweep.commands",  # sweep, bench sweep
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m ssa_sim",
        description="Sky Segmentation Approach (SSA) obstacle-avoidance testbed.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    bench = sub.add_parser("bench", help="benchmarks; each ends with one line '<metric> <value>'")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH")
    bench.set_defaults(func=lambda args: (bench.print_help(), 2)[1])
    for name in COMMAND_MODULES:
        mod = importlib.import_module(name)
        if hasattr(mod, "register"):
            mod.register(sub)
        if hasattr(mod, "register_bench"):
            mod.register_bench(bench_sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s"
    )
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"error: {exc.one_line()}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
