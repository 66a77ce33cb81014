"""The sensitivity curves of issue 14 from finished (or partly finished) sweep folders.

    python -m ssa_sim.report.sensitivity --attitude results/sweeps/sensitivity_attitude \
        --reference results/sweeps/sensitivity_reference --wind results/sweeps/sensitivity_wind \
        results/sweeps/sensitivity_wind_compensated --img docs/img

Per cell: the runs complete so far, and for crashes per run, the mean height and the false climb (the
run's mean height above the control's 250 m: a false climb is undone at the next waypoint, so the mean,
the paper's control figure, is what counts it) the mean with a 95 % interval over seeds (Student t,
n - 1 degrees of freedom; none with one seed). Writes docs/img/sensitivity_attitude.png (false climb against
the injected attitude error, per vehicle, with the no-state reference as a band) and
sensitivity_wind.png, and prints the tables as markdown, with the runs' summed wall time.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

CONTROL_HEIGHT_M = 250.0


@dataclass
class Cell:
    levels: dict[str, str]
    values: dict[str, list[float]] = field(default_factory=dict)
    seeds: list[int] = field(default_factory=list)
    wall_s: float = 0.0

    def add(self, summary: dict, seed: int) -> None:
        self.seeds.append(seed)
        self.wall_s += float(summary.get("wall_time_s") or 0.0)
        row = {
            "crashes": float(summary["crashes"]),
            "height_mean_m": float(summary["height_mean_m"]),
            "false_climb_m": float(summary["height_mean_m"]) - CONTROL_HEIGHT_M,
            "climbs": float(summary.get("climbs") or 0),
        }
        for k, v in row.items():
            self.values.setdefault(k, []).append(v)

    @property
    def n(self) -> int:
        return len(self.seeds)

    def ci(self, metric: str) -> tuple[float, float]:
        """(mean, half-width of the 95 % interval; nan with fewer than 2 seeds)."""
        v = np.asarray(self.values.get(metric, []), dtype=float)
        if v.size == 0:
            return math.nan, math.nan
        if v.size < 2:
            return float(v.mean()), math.nan
        half = float(stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size))
        return float(v.mean()), half


def read_cells(out_dir: str | Path) -> tuple[list[Cell], int]:
    """Cells of a sweep folder in grid order, and its number of planned runs."""
    from ssa_sim.sweep.execute import read_summary

    man = json.loads((Path(out_dir) / "manifest.json").read_text(encoding="utf-8"))
    cells: dict[str, Cell] = {}
    for rec in man["runs"]:
        c = cells.setdefault(rec["cell"], Cell(dict(rec["levels"])))
        # a run kept by --resume ("skipped") has its summary on disk only
        summ = rec.get("summary") or read_summary(Path(out_dir) / rec["dir"], rec.get("config_hash"))
        if rec.get("status") in ("ok", "skipped") and summ:
            c.add(summ, int(rec["seed"]))
    return list(cells.values()), int(man.get("n_runs", len(man["runs"])))


def _fmt(mean_half: tuple[float, float], digits: int = 1) -> str:
    m, h = mean_half
    if not math.isfinite(m):
        return "-"
    return f"{m:.{digits}f}" if not math.isfinite(h) else f"{m:.{digits}f} ± {h:.{digits}f}"


def table(cells: list[Cell], axes: list[str]) -> str:
    head = [*axes, "runs", "crashes / run", "climbs / run", "mean height (m)", "false climb (m)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in cells:
        row = [c.levels.get(a, "") for a in axes]
        control = c.levels.get("path", "control_250m").startswith("control_250m")  # a false climb only there
        row += [str(c.n), _fmt(c.ci("crashes"), 2), _fmt(c.ci("climbs"), 0), _fmt(c.ci("height_mean_m")),
                _fmt(c.ci("false_climb_m")) if control else "-"]  # fmt: skip
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def _errorbar(ax, xs, cells, metric, **kw):
    m = np.array([c.ci(metric)[0] for c in cells])
    h = np.array([c.ci(metric)[1] for c in cells])
    h = np.where(np.isfinite(h), h, 0.0)
    low = np.minimum(h, m) if metric == "crashes" else h  # a count cannot go below zero
    ax.errorbar(xs, m, yerr=np.vstack([low, h]), capsize=3, marker="o", **kw)


def plot_attitude(path: Path, att: list[Cell], ref: list[Cell], axis: str, xlabel: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    colors = {"helicopter": "tab:blue", "fixed_wing": "tab:orange"}
    for veh, col in colors.items():
        cs = sorted(
            (c for c in att if c.levels.get("vehicle") == veh and c.n), key=lambda c: float(c.levels[axis])
        )
        if cs:
            _errorbar(
                ax,
                [float(c.levels[axis]) for c in cs],
                cs,
                "false_climb_m",
                color=col,
                label=f"{veh}, with state",
            )
        for r in ref:
            if r.levels.get("vehicle") == veh and r.n:
                m, h = r.ci("false_climb_m")
                ax.axhline(m, color=col, ls="--", lw=1, label=f"{veh}, no state (n={r.n})")
                if math.isfinite(h):
                    ax.axhspan(m - h, m + h, color=col, alpha=0.12)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("false climb: mean height - 250 m (m)")
    ax.set_title("250 m control, 300 s: mean and 95 % interval over seeds")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_wind(path: Path, wind: list[Cell]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    levels = list(dict.fromkeys(c.levels["wind"] for c in wind))
    x = np.arange(len(levels))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for cond, window, path_, col, label in (
            ("with_state", "-", "control_250m", "tab:orange", "with state"),
            ("no_state", "5", "control_250m", "tab:red", "no state, 5 deg window (paper)"),
            ("no_state", "1.3", "control_250m", "tab:purple", "no state, 1.3 deg window"),
            ("no_state", "5", "control_250m_compensated", "tab:green", "no state, 5 deg, attitude compensation")):  # fmt: skip
        cs = [c for lv in levels for c in wind if c.levels["wind"] == lv and c.levels["vehicle"] == "fixed_wing"
              and c.levels["condition"] == cond and c.levels.get("window_deg", "-") == window
              and c.levels.get("path") == path_ and c.n]  # fmt: skip
        if cs:
            _errorbar(a1, [levels.index(c.levels["wind"]) for c in cs], cs, "height_mean_m", color=col,
                      label=f"fixed wing, {label}")  # fmt: skip
    a1.axhline(CONTROL_HEIGHT_M, color="k", lw=0.8)
    a1.set_ylabel("mean height on the 250 m control (m)")
    hs = [
        c
        for lv in levels
        for c in wind
        if c.levels["wind"] == lv and c.levels["vehicle"] == "helicopter" and c.n
    ]
    if hs:
        _errorbar(a2, [levels.index(c.levels["wind"]) for c in hs], hs, "crashes", color="tab:blue",
                  label="helicopter with state, simple path")  # fmt: skip
    a2.set_ylabel("crashes per run (300 s)")
    for a in (a1, a2):
        a.set_xticks(x, [lv.replace("_", " m/s ") for lv in levels], rotation=20)
        a.set_xlabel("wind (m/s) and turbulence")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("Wind and turbulence: mean and 95 % interval over seeds")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m ssa_sim.report.sensitivity", description=__doc__.split("\n")[0]
    )
    p.add_argument("--attitude", type=Path, help="sweep folder of sensitivity_attitude.yaml")
    p.add_argument("--noise", type=Path, help="sweep folder of sensitivity_noise.yaml")
    p.add_argument("--reference", type=Path, help="sweep folder of sensitivity_reference.yaml")
    p.add_argument("--wind", type=Path, nargs="+",
                   help="sweep folder(s) of sensitivity_wind.yaml (and sensitivity_wind_compensated.yaml)")  # fmt: skip
    p.add_argument("--img", type=Path, default=Path("docs/img"))
    args = p.parse_args(argv)
    ref: list[Cell] = []
    total_wall, total_runs = 0.0, 0
    if args.reference:
        ref, planned = read_cells(args.reference)
        print(
            f"## reference ({sum(c.n for c in ref)} of {planned} runs)\n\n{table(ref, ['vehicle', 'condition'])}\n"
        )
        total_wall += sum(c.wall_s for c in ref)
        total_runs += sum(c.n for c in ref)
    for name, folder, axis, label in (
        (
            "attitude",
            args.attitude,
            "estimator.inject.attitude_bias_deg",
            "attitude bias on roll and pitch (deg)",
        ),
        ("noise", args.noise, "estimator.inject.attitude_noise_deg", "attitude white noise, 1 sigma (deg)"),
    ):
        if folder:
            cells, planned = read_cells(folder)
            print(
                f"## {name} ({sum(c.n for c in cells)} of {planned} runs)\n\n{table(cells, ['vehicle', axis])}\n"
            )
            print(f"wrote {plot_attitude(args.img / f'sensitivity_{name}.png', cells, ref, axis, label)}\n")
            total_wall += sum(c.wall_s for c in cells)
            total_runs += sum(c.n for c in cells)
    if args.wind:
        cells, planned = [], 0
        for folder in args.wind:  # the cells of several sweeps of the same air, in one table and plot
            more, n = read_cells(folder)
            cells, planned = cells + more, planned + n
        print(f"## wind ({sum(c.n for c in cells)} of {planned} runs)\n\n"
              f"{table(cells, ['vehicle', 'condition', 'window_deg', 'path', 'wind'])}\n")  # fmt: skip
        print(f"wrote {plot_wind(args.img / 'sensitivity_wind.png', cells)}\n")
        total_wall += sum(c.wall_s for c in cells)
        total_runs += sum(c.n for c in cells)
    print(f"{total_runs} runs, {total_wall / 60.0:.1f} min of summed run wall time (one worker)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
