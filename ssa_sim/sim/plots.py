"""Plots of a run: top view of the track (Figures 10-12), height over time, and the camera signal
against its threshold with the waypoint height (Figure 15).

Every function takes plain arrays (the trajectory columns of ssa_sim.sim.recorder) and writes one PNG
(plus the other `formats`, pdf / svg, beside it) atomically, with the same bytes for the same run.
Matplotlib runs headless (Agg).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

from ssa_sim.atomic import atomic_file  # noqa: E402

DPI = 200  # print quality: 110 dpi PNGs blur in a paper or on a high-density screen
# No dates or versions in the files, so that the same run writes the same bytes.
_METADATA = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
    "svg": {"Creator": None, "Date": None},
}


def save_figure(fig, path: str | Path, formats: Sequence[str] = ("png",)) -> list[Path]:
    """Write `fig` as PNG to `path` and, for each other format in `formats` (pdf, svg), beside it with that
    suffix; each file atomically. Closes the figure; returns the files written."""
    path, written = Path(path), []
    # svg.hashsalt: fixed clip-path ids (random by default)
    with plt.rc_context({"svg.hashsalt": "ssa_sim"}):
        for fmt in dict.fromkeys(("png", *formats)):
            target = path if fmt == "png" else path.with_suffix(f".{fmt}")
            with atomic_file(target, suffix=f".{fmt}") as tmp:
                # tight: no blank band around an aspect-locked top view
                fig.savefig(
                    tmp, dpi=DPI, format=fmt, metadata=_METADATA[fmt], bbox_inches="tight", pad_inches=0.1
                )
            written.append(target)
    plt.close(fig)
    return written


def track_window(
    x: np.ndarray, y: np.ndarray, waypoints: np.ndarray | None, near_m: float = 60.0
) -> tuple[float, float, float, float] | None:
    """(x0, x1, y0, y1) of the top view: the flown track with a margin (15 % of its span, 15 to 40 m), and
    the waypoints within `near_m` of it (a far one would shrink a short track to a few pixels). None: no
    track."""
    ok = np.isfinite(x) & np.isfinite(y)
    px, py = np.asarray(x, dtype=float)[ok], np.asarray(y, dtype=float)[ok]
    if not len(px):
        if waypoints is None or not len(waypoints):
            return None
        px, py = np.asarray(waypoints, dtype=float)[:1, 0], np.asarray(waypoints, dtype=float)[:1, 1]
    if waypoints is not None and len(waypoints):
        wp = np.asarray(waypoints, dtype=float)[:, :2]
        track = np.stack([px, py], axis=1)[:: max(1, len(px) // 2000)]  # thinned: distances only
        d = np.min(np.linalg.norm(wp[:, None, :] - track[None, :, :], axis=2), axis=1)
        near = wp[d <= near_m]
        px, py = np.concatenate([px, near[:, 0]]), np.concatenate([py, near[:, 1]])
    span = max(float(px.max() - px.min()), float(py.max() - py.min()))
    pad_m = min(40.0, max(15.0, 0.15 * span))
    x0, x1 = float(px.min()) - pad_m, float(px.max()) + pad_m
    y0, y1 = float(py.min()) - pad_m, float(py.max()) + pad_m
    # Keep the window at least 0.45 as high as wide (and vice versa) so that a straight path still shows
    # the obstacles around it, as in the paper's figures.
    w, h = x1 - x0, y1 - y0
    if h < 0.45 * w:
        yc, h = 0.5 * (y0 + y1), 0.45 * w
        y0, y1 = yc - h / 2, yc + h / 2
    elif w < 0.45 * h:
        xc, w = 0.5 * (x0 + x1), 0.45 * h
        x0, x1 = xc - w / 2, xc + w / 2
    return x0, x1, y0, y1


def plot_track(
    path: str | Path,
    traj: dict[str, np.ndarray],
    footprints: Sequence[tuple[np.ndarray, float]],
    crashes: np.ndarray | None = None,
    waypoints: np.ndarray | None = None,
    stars: np.ndarray | None = None,
    title: str = "",
    formats: Sequence[str] = ("png",),
) -> None:
    """Top view: obstacle footprints (grey, shaded by their height), track coloured by height,
    waypoints as white crosses (stars where the height is forced), crashes as red crosses.

    footprints: sequence of (polygon (K,2) ENU x/y in m, top height m); crashes (N,2) x/y;
    waypoints (M,2) x/y; stars: (M,) bool.
    """
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    ax.set_facecolor("#f7f7f4")
    if footprints:
        polys = [np.asarray(p, dtype=float)[:, :2] for p, _ in footprints]
        tops = np.array([h for _, h in footprints], dtype=float)
        pc = PolyCollection(polys, array=tops, cmap="Greys", edgecolors="#777777", linewidths=0.4)
        top = max(1.0, float(tops.max()))
        pc.set_clim(-0.25 * top, 1.15 * top)  # low buildings light grey, the tallest nearly black
        ax.add_collection(pc)
    x, y, z = traj["x_m"], traj["y_m"], traj["z_m"]
    if len(x) >= 2:
        pts = np.stack([x, y], axis=1)
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        lc = LineCollection(segs, array=0.5 * (z[:-1] + z[1:]), cmap="plasma", linewidths=2.6, zorder=3)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, label="height (m)", shrink=0.6)
    if waypoints is not None and len(waypoints):
        wp = np.asarray(waypoints, dtype=float)
        ax.plot(wp[:, 0], wp[:, 1], "--", color="#3060d0", lw=0.8, zorder=2)
        ax.scatter(wp[:, 0], wp[:, 1], marker="x", c="black", s=60, zorder=4, label="waypoint")
        if stars is not None and np.any(stars):
            s = np.asarray(stars, dtype=bool)
            ax.scatter(wp[s, 0], wp[s, 1], marker="*", facecolors="gold", edgecolors="black", s=200,
                       zorder=4, label="forced height")  # fmt: skip
    if crashes is not None and len(crashes):
        c = np.asarray(crashes, dtype=float)
        ax.scatter(c[:, 0], c[:, 1], marker="x", c="red", s=120, linewidths=2.5, zorder=5,
                   label=f"crash ({len(c)})")  # fmt: skip
    ax.set_aspect("equal")
    win = track_window(x, y, waypoints)
    if win is not None:
        ax.set_xlim(win[0], win[1])
        ax.set_ylim(win[2], win[3])
    else:
        ax.autoscale_view()
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(title)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, formats)


def plot_height(
    path: str | Path,
    traj: dict[str, np.ndarray],
    crash_times: np.ndarray | None = None,
    title: str = "",
    formats: Sequence[str] = ("png",),
) -> None:
    """Height (true and estimated) and the height reference over time; obstacle tops under the
    track as a grey area; crashes as red crosses."""
    t = traj["time_s"]
    fig, ax = plt.subplots(figsize=(9, 4.2))
    top = traj.get("obstacle_top_m")
    if top is not None and len(top):
        ax.fill_between(t, 0.0, np.nan_to_num(top), color="#999999", alpha=0.6, step="mid",
                        label="obstacle top under track")  # fmt: skip
    ax.plot(t, traj["height_ref_m"], color="tab:orange", lw=1.0, ls="--", label="waypoint height")
    ax.plot(t, traj["est_z_m"], color="tab:green", lw=0.6, alpha=0.7, label="estimated height")
    ax.plot(t, traj["z_m"], color="tab:blue", lw=1.3, label="height")
    if crash_times is not None and len(crash_times):
        zc = np.interp(crash_times, t, traj["z_m"]) if len(t) else np.zeros(len(crash_times))
        ax.scatter(crash_times, zc, marker="x", c="red", s=90, linewidths=2.2, zorder=5, label="crash")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("height (m)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, formats)


def plot_signal(
    path: str | Path,
    traj: dict[str, np.ndarray],
    threshold: float,
    signal_column: str,
    title: str = "",
    formats: Sequence[str] = ("png",),
    label: str = "camera signal",
    axis_label: str = "signal",
) -> None:
    """Figure 15: left a policy's camera signal (its telemetry column) against the threshold, right the
    waypoint height over time (with the aircraft's height for reference)."""
    t = traj["time_s"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.plot(t, traj[signal_column], color="tab:blue", lw=1.0, label=label)
    a1.axhline(threshold, color="black", lw=1.5, label="threshold")
    a1.set_xlabel("time (s)")
    a1.set_ylabel(axis_label)
    a1.legend(loc="upper left", fontsize=8)
    a1.grid(alpha=0.3)
    a2.plot(t, traj["height_ref_m"], color="tab:orange", lw=1.5, label="waypoint height")
    a2.plot(t, traj["z_m"], color="tab:blue", lw=0.8, alpha=0.7, label="aircraft height")
    top = traj.get("obstacle_top_m")
    if top is not None and len(top):
        a2.fill_between(t, 0.0, np.nan_to_num(top), color="#999999", alpha=0.5, step="mid",
                        label="obstacle top under track")  # fmt: skip
    a2.set_xlabel("time (s)")
    a2.set_ylabel("height (m)")
    a2.legend(loc="upper left", fontsize=8)
    a2.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, formats)
