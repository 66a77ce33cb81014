"""Shared fixtures of the sweep tests: toy experiment files and one 2-worker LocalCluster per module."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

TOY = "ssa_sim.sweep.testing:TOY_BACKEND"
ROOT = Path(__file__).resolve().parents[2]


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


@pytest.fixture
def toy_files(tmp_path: Path):
    """A toy base experiment and a function writing a sweep file next to it."""
    write(tmp_path / "base.yaml", "name: toy\nduration_s: 5\n")

    def sweep(text: str, name: str = "sweep.yaml") -> Path:
        return write(tmp_path / name, text)

    return sweep


def cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """`python -m ssa_sim ARGS` in the project root."""
    return subprocess.run([sys.executable, "-m", "ssa_sim", *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=timeout)  # fmt: skip


@pytest.fixture(scope="module")
def client():
    """A real LocalCluster: 2 single-threaded worker processes (as `sweep --workers 2` starts)."""
    from ssa_sim.sweep.cluster import WorkerSetup, start_local

    cluster, client = start_local(2)
    client.register_plugin(WorkerSetup(None))
    client.wait_for_workers(2)
    yield client
    client.close()
    cluster.close()
