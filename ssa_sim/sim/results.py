"""Results of one run: the summary and the files of the run folder.

Folder layout (see docs/architecture.md): config.yaml (resolved), trajectory.csv, events.csv,
summary.json, track.png, height.png (+ signal.png when the policy plots a signal, onboard.mp4 with --video).
The caller writes into the temporary folder of ssa_sim.atomic.atomic_dir, so a reader never sees a
half-written run.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ssa_sim.provenance import provenance
from ssa_sim.sim.experiment import ExperimentConfig, config_hash, dump_experiment_yaml
from ssa_sim.sim.recorder import Recorder

# Summary keys whose values legitimately differ between identical runs (everything else must not).
TIMING_KEYS = ("wall_time_s", "rtf")
FOLLOW_ON_S = 5.0


def _f(v: float) -> float | None:
    """JSON-safe float rounded to 1e-6 (NaN -> None)."""
    v = float(v)
    return None if not math.isfinite(v) else round(v, 6)


def build_summary(cfg: ExperimentConfig, res) -> dict:
    """The summary of a run (what summary.json holds) from its RunResult (ssa_sim.sim.core). Heights are
    true heights over the whole run; the policy adds its own keys (e.g. its crash explanation)."""
    rec: Recorder = res.recorder
    sim_time_s, wall_time_s = res.sim_time_s, res.wall_time_s
    traj = rec.trajectory()
    z = traj["z_m"]
    crashes = rec.events_of("crash")
    t = traj["time_s"]
    climbing = traj.get("climbing", np.zeros(len(t)))  # a policy column: a plug-in may not have it
    dt_log = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    return {
        "name": cfg.name,
        "seed": cfg.seed,
        "config_hash": config_hash(cfg),
        **provenance(),
        "vehicle": cfg.vehicle.kind,
        "condition": cfg.condition,
        "mission": cfg.mission.preset or "inline",
        "world": cfg.world,
        "sky": cfg.sky,
        "segmenter": cfg.segmenter.name,
        "policy": cfg.ssa.policy,
        "avoidance": cfg.avoidance,
        "crashes": len(crashes),
        "crash_obstacles": [e[5] for e in crashes],
        # crashes within 5 s of the previous one: usually a follow-on of being put back above an obstacle
        # next to a taller one (the row of chimneys)
        "crashes_within_5s_of_previous": sum(
            1 for a, b in zip(crashes[:-1], crashes[1:], strict=False) if b[0] - a[0] <= FOLLOW_ON_S
        ),
        "height_mean_m": _f(np.mean(z)) if len(z) else None,
        "height_std_m": _f(np.std(z)) if len(z) else None,
        "height_max_m": _f(np.max(z)) if len(z) else None,
        "height_final_m": _f(z[-1]) if len(z) else None,
        "sim_time_s": _f(sim_time_s),
        "wall_time_s": round(float(wall_time_s), 3),
        "rtf": round(sim_time_s / wall_time_s, 3) if wall_time_s > 0 else None,
        "waypoints_reached": int(res.waypoints_reached),
        "waypoints_total": int(res.waypoints_total),
        "completed": bool(res.completed),
        "stop_reason": res.stop_reason,
        "camera_frames": int(res.camera_frames),
        "climbs": rec.count("climb_start"),
        "climbing_time_s": _f(float(np.nansum(climbing)) * dt_log),
        "uncertainty_refusals": rec.count("uncertainty_refusal"),
        "attitude_refusals": rec.count("attitude_refusal"),
        "theta_r_exceeds_max": rec.count("theta_r_exceeds_max"),
        **res.policy_summary,
        "trajectory_rows": len(t),
        **_path_keys(traj, rec),
    }


def _path_keys(traj: dict, rec: Recorder) -> dict:
    """Issue 13's efficiency figures: the flown 3-D path length over the logged trajectory (respawn jumps
    included) and the flight time, the time of the mission's `completed` event (None if not completed)."""
    xyz = (
        np.stack([traj["x_m"], traj["y_m"], traj["z_m"]], axis=1) if len(traj["time_s"]) else np.zeros((0, 3))
    )
    length = float(np.linalg.norm(np.diff(xyz, axis=0), axis=1).sum()) if len(xyz) > 1 else 0.0
    done = rec.events_of("completed")
    return {"path_length_m": _f(length), "flight_time_s": _f(done[0][0]) if done else None}


def summaries_equal_ignoring_timing(a: dict, b: dict) -> bool:
    return {k: v for k, v in a.items() if k not in TIMING_KEYS} == {
        k: v for k, v in b.items() if k not in TIMING_KEYS
    }


def write_run_files(
    folder: Path,
    cfg: ExperimentConfig,
    rec: Recorder,
    summary: dict,
    *,
    footprints: Sequence[tuple] = (),
    signal_plot=None,
) -> None:
    """Write config.yaml, trajectory.csv, events.csv, summary.json and the plots into `folder`.

    footprints: World.footprints() entries, (name, (K,2) polygon, top_m). signal_plot: the policy's
    SignalPlot (a telemetry column against its threshold), or None."""
    folder = Path(folder)
    (folder / "config.yaml").write_text(dump_experiment_yaml(cfg), encoding="utf-8")
    (folder / "trajectory.csv").write_text(rec.trajectory_csv(), encoding="utf-8")
    (folder / "events.csv").write_text(rec.events_csv(), encoding="utf-8")
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    if not cfg.output.plots:
        return
    from ssa_sim.sim.plots import plot_height, plot_signal, plot_track

    traj = rec.trajectory()
    crashes = rec.events_of("crash")
    crash_xy = np.array([[e[2], e[3]] for e in crashes]) if crashes else None
    crash_t = np.array([e[0] for e in crashes]) if crashes else None
    wps = cfg.mission.resolved_waypoints()
    wp_xy = np.array([[w.x_m, w.y_m] for w in wps])
    stars = np.array([w.height_m is not None for w in wps])
    title = f"{cfg.name} ({cfg.vehicle.kind}, {cfg.condition}, seed {cfg.seed}): {summary['crashes']} crashes"
    polys = [(np.asarray(fp[-2], dtype=float), float(fp[-1])) for fp in footprints]
    fmts = cfg.output.figures
    plot_track(folder / "track.png", traj, polys, crash_xy, wp_xy, stars, title=title, formats=fmts)
    plot_height(folder / "height.png", traj, crash_t, title=title, formats=fmts)
    sp = signal_plot
    if sp is not None and sp.column in traj and np.any(np.isfinite(traj[sp.column])):
        plot_signal(folder / cfg.output.signal_plot, traj, sp.threshold, sp.column,
                    title=f"{cfg.name}: camera signal and waypoint height", label=sp.label,
                    axis_label=sp.axis_label, formats=fmts)  # fmt: skip
