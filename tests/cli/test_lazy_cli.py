"""The CLI's command tables (ssa_sim.cli.COMMANDS / BENCHES) against what each module registers, and
the start-up cost they buy: `--help` imports no subsystem."""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ssa_sim import cli

ROOT = Path(__file__).resolve().parents[2]


def _registered(kind: str) -> dict[str, tuple[str, str]]:
    """name -> (module, help) as the modules themselves register them (kind: register / register_bench)."""
    table = cli.COMMANDS if kind == "register" else cli.BENCHES
    out: dict[str, tuple[str, str]] = {}
    for mod_name in dict.fromkeys(m for m, _ in table.values()):
        parser = argparse.ArgumentParser()
        sub = parser.add_subparsers()
        getattr(importlib.import_module(mod_name), kind)(sub)
        helps = {a.dest: a.help for a in sub._choices_actions}
        for name in sub.choices:
            assert name not in out, f"{name} registered by {out[name][0]} and {mod_name}"
            out[name] = (mod_name, helps[name])
    return out


@pytest.mark.parametrize("kind", ["register", "register_bench"])
def test_tables_match_what_modules_register(kind):
    table = cli.COMMANDS if kind == "register" else cli.BENCHES
    assert _registered(kind) == table


def test_every_commands_module_is_in_a_table():
    # A module of ssa_sim/cli/ must be in the tables, or its commands vanish.
    listed = {m for m, _ in cli.COMMANDS.values()} | {m for m, _ in cli.BENCHES.values()}
    found = {f"ssa_sim.cli.{p.stem}" for p in (ROOT / "ssa_sim" / "cli").glob("*.py") if p.stem != "__init__"}
    assert found == listed


def _imports_after(args: list[str]) -> set[str]:
    code = (
        f"import sys\nfrom ssa_sim.cli import main\ntry:\n    main({args!r})\nexcept SystemExit:\n    pass\n"
        "print('\\n'.join(m for m in sys.modules if m.startswith('ssa_sim')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    return set(out.stdout.split())


def test_top_help_imports_no_subsystem():
    mods = _imports_after(["--help"])
    assert not {m for m in mods if m.startswith("ssa_sim.cli.")}, mods
    assert "ssa_sim.cli" in mods


def test_command_help_imports_only_its_module():
    mods = _imports_after(["run", "--help"])
    assert "ssa_sim.cli.sim" in mods
    others = {m for m in mods if m.startswith("ssa_sim.cli.")} - {"ssa_sim.cli.sim"}
    assert not others, others
    mods = _imports_after(["bench", "ssa", "--help"])
    assert {m for m in mods if m.startswith("ssa_sim.cli.")} == {"ssa_sim.cli.ssa"}


def test_help_under_one_second():
    cmd = [sys.executable, "-m", "ssa_sim", "--help"]
    subprocess.run(cmd, capture_output=True, cwd=ROOT, check=True)  # warm disk cache
    walls = []
    for _ in range(3):
        t0 = time.perf_counter()
        out = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=30)
        walls.append(time.perf_counter() - t0)
        assert out.returncode == 0
    assert min(walls) <= 1.0, walls
    for name in [*cli.COMMANDS, "bench"]:
        assert name in out.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["bench", "--help"],
        ["-v", "run", "--help"],
        ["sweep", "--help"],
        ["bench", "soak", "--help"],
        ["eval-seg", "--help"],
    ],
)
def test_subcommand_help_works(args):
    out = subprocess.run(
        [sys.executable, "-m", "ssa_sim", *args], capture_output=True, text=True, cwd=ROOT, timeout=60
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: python -m ssa_sim")
    assert out.stderr == ""


def test_option_before_command_still_dispatches():
    # `-v` before the command: the guessed command is still the real one, with its own arguments.
    argv = ["-v", "bench", "ssa"]
    args = cli.build_parser(argv).parse_args(argv)
    assert args.verbose and callable(args.func) and not getattr(args, "_lazy", None)


def test_unknown_command_is_exit_2():
    out = subprocess.run(
        [sys.executable, "-m", "ssa_sim", "fly"], capture_output=True, text=True, cwd=ROOT, timeout=30
    )
    assert out.returncode == 2
    assert "invalid choice" in out.stderr
