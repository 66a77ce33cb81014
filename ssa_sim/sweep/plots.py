"""Sweep plots: the seeds' tracks per condition (Figures 10-12 analogues) and height distributions.

Reads each complete run's trajectory.csv (columns of ssa_sim.sim.recorder: time_s, x_m, y_m, z_m,
optionally obstacle_top_m), events.csv (crash rows) and config.yaml (world and waypoints). Headless
matplotlib (Agg); every figure is written atomically as PNG (and the other `formats`, pdf / svg, beside it)
by ssa_sim.sim.plots.save_figure.
"""

from __future__ import annotations

import csv
import logging
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from ssa_sim.sim.plots import save_figure  # noqa: E402
from ssa_sim.sweep.plan import safe_name  # noqa: E402

log = logging.getLogger(__name__)

PATH_AXIS = "path"  # the axis whose levels become side-by-side panels (simple | complex | control)


def read_trajectory(
    folder: Path, columns=("time_s", "x_m", "y_m", "z_m", "obstacle_top_m")
) -> dict[str, np.ndarray]:
    """Column -> (N,) float array of the run's trajectory.csv (empty cells are NaN; absent columns left out)."""
    with open(folder / "trajectory.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    out = {}
    for c in columns:
        if c in head:
            j = head.index(c)
            out[c] = np.array([float(r[j]) if r[j] != "" else np.nan for r in rows[1:]], dtype=float)
    return out


def read_crashes(folder: Path) -> np.ndarray:
    """(K, 3) x, y, z of the run's crash events (empty when none or no events.csv)."""
    p = folder / "events.csv"
    if not p.exists():
        return np.zeros((0, 3))
    with open(p, newline="", encoding="utf-8") as f:
        pts = [
            [float(r["x_m"]), float(r["y_m"]), float(r["z_m"])]
            for r in csv.DictReader(f)
            if r["kind"] == "crash"
        ]
    return np.array(pts, dtype=float).reshape(-1, 3)


def _scene(folder: Path) -> tuple[list[tuple[np.ndarray, float]], np.ndarray]:
    """(footprints [(polygon, top_m)], waypoints (M, 2)) from the run's config.yaml; empty if unknown."""
    footprints, wps = [], np.zeros((0, 2))
    try:
        cfg = yaml.safe_load((folder / "config.yaml").read_text(encoding="utf-8")) or {}
    except OSError:
        return footprints, wps
    mission = cfg.get("mission") or {}
    if isinstance(mission, dict) and mission.get("waypoints"):
        wps = np.array([[w["x_m"], w["y_m"]] for w in mission["waypoints"]], dtype=float)
    if cfg.get("world"):
        try:
            from ssa_sim.sim.experiment import resolve_path
            from ssa_sim.world.world import load_world

            world = load_world(resolve_path(cfg["world"]))
            footprints = [(poly, top) for _, poly, top in world.footprints()]
        except Exception as exc:  # plots are a convenience: a world we cannot read only loses the footprints
            log.warning("no footprints for %s: %s", folder.name, exc)
    return footprints, wps


def plot_tracks_by_condition(plot_dir: Path, axes: list[str], cells, formats=("png",)) -> list[Path]:
    """One PNG per condition (the cell's levels minus `path`): a top view and the height over time per
    path level, every seed's track overlaid, crashes as red crosses. Returns the files written."""
    groups: dict[tuple, list] = {}
    for c in cells:
        if c.run_dirs:
            key = tuple((a, c.levels[a]) for a in axes if a != PATH_AXIS)
            groups.setdefault(key, []).append(c)
    written = []
    for key, group in groups.items():
        label = "-".join(v for _, v in key) or "all"
        fig, axs = plt.subplots(2, len(group), figsize=(6.0 * len(group), 9.0), squeeze=False,
                                gridspec_kw={"height_ratios": [2.2, 1.0]})  # fmt: skip
        for j, c in enumerate(group):
            top, side = axs[0, j], axs[1, j]
            footprints, wps = _scene(c.run_dirs[0])
            if footprints:
                pc = PolyCollection([p[:, :2] for p, _ in footprints], array=np.array([h for _, h in footprints]),
                                    cmap="Greys", edgecolors="#777777", linewidths=0.3)  # fmt: skip
                top.add_collection(pc)
            colors = plt.cm.tab10(np.linspace(0, 1, 10))
            n_crash = 0
            for k, folder in enumerate(c.run_dirs):
                tr = read_trajectory(folder)
                col = colors[k % 10]
                seed = c.seeds[k] if k < len(c.seeds) else k
                top.plot(tr["x_m"], tr["y_m"], color=col, lw=0.9, alpha=0.85, label=f"seed {seed}")
                side.plot(tr["time_s"], tr["z_m"], color=col, lw=0.8, alpha=0.85)
                cr = read_crashes(folder)
                n_crash += len(cr)
                if len(cr):
                    top.scatter(cr[:, 0], cr[:, 1], marker="x", c="red", s=90, linewidths=2.2, zorder=5)
            if "obstacle_top_m" in (tr := read_trajectory(c.run_dirs[0])):
                side.fill_between(tr["time_s"], 0, np.nan_to_num(tr["obstacle_top_m"]), color="#aaaaaa",
                                  alpha=0.5, step="mid", label="obstacle top under the first seed's track")  # fmt: skip
                side.legend(loc="upper left", fontsize=7)
            if len(wps):
                top.plot(wps[:, 0], wps[:, 1], "--", color="#3060c0", lw=0.7)
                top.scatter(wps[:, 0], wps[:, 1], marker="x", c="blue", s=40, zorder=4)
            top.legend(loc="upper right", fontsize=7, ncols=2)
            top.set_aspect("equal", adjustable="datalim")
            top.autoscale_view()
            top.set_xlabel("east (m)")
            top.set_ylabel("north (m)")
            top.set_title(f"{c.levels.get(PATH_AXIS, c.cell)}: {len(c.run_dirs)} seeds, {n_crash} crashes")
            side.set_xlabel("time (s)")
            side.set_ylabel("height (m)")
            side.set_ylim(bottom=0)
            side.grid(alpha=0.3)
        fig.suptitle(f"Tracks, {label}")
        fig.tight_layout()
        path = Path(plot_dir) / f"tracks_{safe_name(label)}.png"
        written += save_figure(fig, path, formats)
    return written


def plot_heights(path: Path, cells, formats=("png",)) -> Path | None:
    """Box plots of the true height (all logged samples of all seeds pooled) per cell, and per cell the
    distribution of the per-run mean height over seeds as dots."""
    data, labels, means = [], [], []
    for c in cells:
        if not c.run_dirs:
            continue
        z = [read_trajectory(f, ("z_m",))["z_m"] for f in c.run_dirs]
        data.append(np.concatenate(z))
        means.append([float(np.nanmean(v)) for v in z])
        labels.append(c.cell)
    if not data:
        return None
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(data) + 2), 5.0))
    ax.boxplot(data, showfliers=False, whis=(1, 99))
    ax.set_xticks(range(1, len(labels) + 1), labels, rotation=30, ha="right", fontsize=8)
    for i, m in enumerate(means, start=1):
        ax.scatter(np.full(len(m), i) + 0.25, m, s=12, c="tab:red", zorder=3,
                   label="per-seed mean" if i == 1 else None)  # fmt: skip
    ax.set_ylabel("height (m)")
    # Two lines: on one, a narrow figure (few cells) clipped the title at both sides.
    ax.set_title("Height distribution per cell\nboxes: pooled samples, whiskers 1-99 %", fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, formats)
    return Path(path)
