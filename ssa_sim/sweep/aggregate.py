"""Aggregate a finished (or partly finished) sweep folder into the results table and plots.

Reads DIR/manifest.json and every run's summary.json; writes, atomically:
- DIR/table.csv and DIR/table.md: per cell (grid point minus seed) the number of runs, failures and
  missing runs, mean +- std over seeds (sample std, ddof=1) of crashes, mean height and height std
  (both over each run's trajectory), and the paper's figure beside each where the paper has one;
- DIR/plots/tracks_<group>.png (Figures 10-12 analogues) and DIR/plots/heights.png (see plots.py).
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ssa_sim.atomic import write_text
from ssa_sim.errors import InputError
from ssa_sim.sweep.execute import read_summary
from ssa_sim.sweep.paper import PaperFigure, paper_figure

log = logging.getLogger(__name__)

METRICS = ("crashes", "height_mean_m", "height_std_m", "path_length_m", "flight_time_s")
PAPER_METRICS = METRICS[:3]  # the paper states no path length or flight time


@dataclass
class CellStats:
    """One row of the table: a cell's runs, and per metric the values of its complete runs (by seed)."""

    cell: str
    levels: dict[str, str]
    n_runs: int = 0
    n_failed: int = 0
    n_missing: int = 0
    values: dict[str, list[float]] = field(default_factory=lambda: {m: [] for m in METRICS})
    run_dirs: list[Path] = field(default_factory=list)  # complete runs, for the plots
    seeds: list[int] = field(default_factory=list)  # their seeds
    paper: PaperFigure | None = None

    @property
    def n_ok(self) -> int:
        return len(self.run_dirs)

    def mean_std(self, metric: str) -> tuple[float, float]:
        v = np.array([x for x in self.values[metric] if x is not None and math.isfinite(x)], dtype=float)
        if v.size == 0:
            return math.nan, math.nan
        return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else math.nan


def read_manifest(out_dir: Path) -> dict:
    try:
        return json.loads((Path(out_dir) / "manifest.json").read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(out_dir, None, "no manifest.json: not a sweep folder") from None
    except ValueError as exc:
        raise InputError(Path(out_dir) / "manifest.json", None, f"unreadable: {exc}") from None


def collect(out_dir: str | Path) -> tuple[list[str], list[CellStats]]:
    """(axis names, one CellStats per cell in grid order) from the sweep folder."""
    out_dir = Path(out_dir)
    man = read_manifest(out_dir)
    cells: dict[str, CellStats] = {}
    for rec in man["runs"]:
        c = cells.setdefault(rec["cell"], CellStats(rec["cell"], dict(rec["levels"])))
        c.n_runs += 1
        folder = out_dir / rec["dir"]
        summary = read_summary(folder, rec.get("config_hash"))
        if summary is not None:
            c.run_dirs.append(folder)
            c.seeds.append(int(rec.get("seed", len(c.seeds))))
            for m in METRICS:
                c.values[m].append(summary.get(m))
        elif rec["status"] == "failed" or (folder / "error.txt").exists():
            c.n_failed += 1
        else:
            c.n_missing += 1
    for c in cells.values():
        c.paper = paper_figure(c.levels)
    return list(man.get("axes", [])), list(cells.values())


def _num(v: float | None, digits: int) -> str:
    return "" if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def table_csv(axes: list[str], cells: list[CellStats]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["cell", *axes, "n_runs", "n_ok", "n_failed", "n_missing"]
    for m in METRICS:
        head += [f"{m}_mean", f"{m}_std"]
    head += [f"paper_{m}" for m in PAPER_METRICS]
    w.writerow(head)
    for c in cells:
        row = [c.cell, *[c.levels.get(a, "") for a in axes], c.n_runs, c.n_ok, c.n_failed, c.n_missing]
        for m in METRICS:
            mu, sd = c.mean_std(m)
            row += [_num(mu, 4), _num(sd, 4)]
        row += [_num(getattr(c.paper, m), 2) if c.paper else "" for m in PAPER_METRICS]
        w.writerow(row)
    return buf.getvalue()


def _pm(mu: float, sd: float, digits: int) -> str:
    if not math.isfinite(mu):
        return "—"
    return f"{mu:.{digits}f} ± {sd:.{digits}f}" if math.isfinite(sd) else f"{mu:.{digits}f}"


def table_md(name: str, cells: list[CellStats]) -> str:
    """The markdown table: ours (mean ± std over seeds) beside the paper's figure."""
    lines = [
        f"# Sweep {name}: results per cell",
        "",
        "Mean ± std over seeds (sample std; a single seed shows the value alone). Height mean and height "
        "std are taken over each run's trajectory (true height); the paper's σ(h) is the same within-run "
        "statistic. Paper figures from section 4 of de Croon et al., where the text states one. Path length: "
        "the logged 3-D track; flight time: the mission's completed event, over the runs that completed.",
        "",
        "| cell | runs ok / total | failed | crashes | paper | height mean (m) | paper | height std (m) | paper "
        "| path length (m) | flight time (s) | completed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in cells:
        p = c.paper
        row = [
            c.cell,
            f"{c.n_ok} / {c.n_runs}" + (f" ({c.n_missing} missing)" if c.n_missing else ""),
            str(c.n_failed),
            _pm(*c.mean_std("crashes"), 2),
            _num(p.crashes, 0) if p and p.crashes is not None else "—",
            _pm(*c.mean_std("height_mean_m"), 1),
            _num(p.height_mean_m, 1) if p and p.height_mean_m is not None else "—",
            _pm(*c.mean_std("height_std_m"), 2),
            _num(p.height_std_m, 2) if p and p.height_std_m is not None else "—",
            _pm(*c.mean_std("path_length_m"), 0),
            _pm(*c.mean_std("flight_time_s"), 0),
            f"{sum(v is not None for v in c.values['flight_time_s'])} / {c.n_ok}",
        ]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def aggregate(out_dir: str | Path, *, plots: bool = True, figures=("png",)) -> list[CellStats]:
    """Write table.csv, table.md (and the plots, in the `figures` formats) of the sweep folder; returns
    the cells."""
    out_dir = Path(out_dir)
    man = read_manifest(out_dir)
    axes, cells = collect(out_dir)
    write_text(out_dir / "table.csv", table_csv(axes, cells))
    write_text(out_dir / "table.md", table_md(man.get("sweep", out_dir.name), cells))
    if plots:
        from ssa_sim.sweep.plots import plot_heights, plot_tracks_by_condition

        plot_tracks_by_condition(out_dir / "plots", axes, cells, figures)
        plot_heights(out_dir / "plots" / "heights.png", cells, figures)
    return cells
