"""Shared fixtures of the sweep tests: toy experiment files and one 2-worker LocalCluster per module."""

from __future__ import annotations

from pathlib import Path

import pytest
from sweep_helpers import write


@pytest.fixture
def toy_files(tmp_path: Path):
    """A toy base experiment and a function writing a sweep file next to it."""
    write(tmp_path / "base.yaml", "name: toy\nduration_s: 5\n")

    def sweep(text: str, name: str = "sweep.yaml") -> Path:
        return write(tmp_path / name, text)

    return sweep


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
