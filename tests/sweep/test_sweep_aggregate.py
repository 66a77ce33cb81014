"""The results table from a sweep folder: per-cell mean ± std over seeds, failures, the paper's figures."""

from __future__ import annotations

import csv
import json

from ssa_sim.sweep.aggregate import aggregate


def _fake_sweep(out, cells):
    """A sweep folder by hand: cells = {name: (levels, [summary or 'failed' or None per seed])}."""
    runs = []
    for cell, (levels, per_seed) in cells.items():
        for seed, s in enumerate(per_seed):
            d = f"runs/{cell}-seed{seed}_{seed:012d}"
            (out / d).mkdir(parents=True)
            if isinstance(s, dict):
                (out / d / "summary.json").write_text(json.dumps(s))
                (out / d / "trajectory.csv").write_text("time_s,x_m,y_m,z_m\n0,0,0,10\n1,5,0,12\n")
            elif s == "failed":
                (out / d / "error.txt").write_text("boom")
            runs.append({"name": f"{cell}-seed{seed}", "cell": cell, "levels": levels, "seed": seed, "dir": d,
                         "status": "ok" if isinstance(s, dict) else (s or "cancelled")})  # fmt: skip
    axes = list(next(iter(cells.values()))[0])
    (out / "manifest.json").write_text(json.dumps({"sweep": "fake", "axes": axes, "runs": runs}))


def test_table_has_mean_std_over_seeds_failures_and_paper_figures(tmp_path):
    def s(c, h, sd, t=None):
        return {
            "crashes": c,
            "height_mean_m": h,
            "height_std_m": sd,
            "path_length_m": 100.0 * h,
            "flight_time_s": t,
        }

    lv = lambda p: {"vehicle": "fixed_wing", "condition": "no_state", "path": p}  # noqa: E731
    _fake_sweep(tmp_path, {
        "fw-simple": (lv("simple"), [s(0, 20.0, 1.0, 300.0), s(1, 22.0, 2.0, 320.0), s(2, 27.0, 3.0)]),
        "fw-control": (lv("control_250m"), [s(0, 251.0, 0.5), "failed", None]),
    })  # fmt: skip
    cells = aggregate(tmp_path)
    assert [(c.n_ok, c.n_failed, c.n_missing) for c in cells] == [(3, 0, 0), (1, 1, 1)]
    rows = list(csv.DictReader((tmp_path / "table.csv").open()))
    a, b = rows
    assert (a["crashes_mean"], a["crashes_std"]) == ("1.0000", "1.0000")
    assert (a["height_mean_m_mean"], a["height_mean_m_std"]) == ("23.0000", "3.6056")  # sample std
    assert (a["paper_crashes"], a["paper_height_mean_m"]) == ("2.00", "")
    assert (b["height_mean_m_mean"], b["height_mean_m_std"]) == ("251.0000", "")  # one seed: no std
    assert (b["paper_height_mean_m"], b["paper_height_std_m"]) == ("252.30", "0.70")
    md = (tmp_path / "table.md").read_text()
    assert (a["path_length_m_mean"], a["flight_time_s_mean"]) == ("2300.0000", "310.0000")  # completed only
    assert (
        "| fw-simple | 3 / 3 | 0 | 1.00 ± 1.00 | 2 | 23.0 ± 3.6 | — | 2.00 ± 1.00 | — | 2300 ± 361 | 310 ± 14 | 2 / 3 |"
        in md
    )
    assert "| fw-control | 1 / 3 (1 missing) | 1 | 0.00 | — | 251.0 | 252.3 | 0.50 | 0.70 |" in md
    assert (tmp_path / "plots" / "tracks_fixed_wing-no_state.png").exists()
