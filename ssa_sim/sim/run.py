"""Run one experiment and write its results folder atomically.

`run_experiment(cfg, out_dir)` is what `python -m ssa_sim run` and the sweeps call. The renderer and the
segmenter are cached per process by their own packages, so a Dask worker builds them once.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

from ssa_sim.atomic import atomic_dir, raise_if_interrupted
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import ExperimentConfig
from ssa_sim.sim.observers import ProgressBar, SignalCheck, VideoObserver
from ssa_sim.sim.results import build_summary, write_run_files

log = logging.getLogger(__name__)


def run_experiment(
    cfg: ExperimentConfig, out_dir: Path, *, video: bool = False, progress: bool = True
) -> dict:
    """Simulate `cfg`, write `out_dir` (config.yaml, trajectory.csv, events.csv, summary.json, plots,
    onboard.mp4 with video) in one rename, and return the summary."""
    with atomic_dir(Path(out_dir)) as tmp:
        observers, sink = [SignalCheck()], None
        if progress:
            observers.append(ProgressBar(cfg.duration_s, cfg.name))
        if video:
            from ssa_sim.sim.video import OnboardVideo

            sink = OnboardVideo(
                tmp / "onboard.mp4", cfg.rates.camera_hz, cfg.ssa.tau_b_px, every=cfg.output.video_every
            )
            observers.append(VideoObserver(sink))
        sim = Simulation(cfg, observers=observers)
        try:
            res = sim.run()
        finally:
            for o in observers:
                o.close()
            if sink is not None:
                sink.close()
        summary = build_summary(cfg, res)
        write_run_files(tmp, cfg, res.recorder, summary, footprints=sim.world.footprints(),
                        signal_plot=res.signal_plot)  # fmt: skip
        raise_if_interrupted()  # a signal swallowed after the last frame must not commit the result
    log.info("%s: %s", cfg.name, json.dumps({k: summary[k] for k in ("crashes", "height_mean_m", "rtf")}))
    return summary
