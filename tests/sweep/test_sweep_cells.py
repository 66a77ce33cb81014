"""`sweep --cells`: run part of a sweep file; the other cells keep their finished runs in the table."""

from __future__ import annotations

import json

from sweep_helpers import TOY, cli

SWEEP = """
    name: cells
    base: base.yaml
    seeds: [0, 1]
    grid:
      vehicle: {helicopter: {vehicle: helicopter}, fixed_wing: {vehicle: fixed_wing}}
      path: {simple: {path: simple}}
"""


def _statuses(out):
    man = json.loads((out / "manifest.json").read_text())
    return {r["name"]: r["status"] for r in man["runs"]}


def test_cells_runs_only_the_matching_cells_then_the_rest(toy_files, tmp_path):
    path, out = toy_files(SWEEP), tmp_path / "out"
    args = [
        "sweep",
        str(path),
        "--out",
        str(out),
        "--workers",
        "1",
        "--backend",
        TOY,
        "--no-progress",
        "--no-plots",
    ]
    res = cli(*args, "--cells", "helicopter-*", timeout=300)
    assert res.returncode == 0, res.stderr
    assert "2 cells, 4 runs (--cells: 1 of them, 2 runs)" in res.stdout
    assert "runs: 2 ok, 0 skipped (complete), 0 failed, 2 not selected" in res.stdout, res.stdout
    st = _statuses(out)
    assert st == {"helicopter-simple-seed0": "ok", "helicopter-simple-seed1": "ok",
                  "fixed_wing-simple-seed0": "not_selected", "fixed_wing-simple-seed1": "not_selected"}  # fmt: skip
    assert "| helicopter-simple | 2 / 2 |" in (out / "table.md").read_text()
    res = cli(*args, "--cells", "fixed_wing-simple", timeout=300)
    assert res.returncode == 0, res.stderr
    assert "runs: 2 ok, 2 skipped (complete), 0 failed, 0 not selected" in res.stdout, res.stdout
    table = (out / "table.md").read_text()
    assert "| helicopter-simple | 2 / 2 |" in table and "| fixed_wing-simple | 2 / 2 |" in table


def test_cells_that_match_nothing_exit_2_naming_the_cells(toy_files, tmp_path):
    path, out = toy_files(SWEEP), tmp_path / "out"
    res = cli("sweep", str(path), "--out", str(out), "--backend", TOY, "--cells", "nosuch*")
    assert res.returncode == 2, res.stderr
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and "--cells" in err[0] and "helicopter-simple" in err[0], res.stderr
    assert not out.exists()
