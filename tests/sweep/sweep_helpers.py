"""Helpers shared by the sweep tests (a uniquely named module: several conftest.py files exist)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

TOY = "ssa_sim.sweep.testing:TOY_BACKEND"
ROOT = Path(__file__).resolve().parents[2]


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """`python -m ssa_sim ARGS` in the project root."""
    return subprocess.run([sys.executable, "-m", "ssa_sim", *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=timeout)  # fmt: skip
