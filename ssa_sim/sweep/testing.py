"""A toy experiment backend for testing the sweep machinery in milliseconds, on real Dask workers.

It mimics the contract of ssa_sim.sim (load with "dotted.key=value" overrides, config hash, a run that
writes summary.json and trajectory.csv atomically) without rendering or flying anything. Its knobs let
tests make a run slow (`sleep_s`), fail (`fail`), kill its worker (`die`), or log each attempt with its process id (`log_dir`).
It lives in the package, not in tests/, because Dask worker processes must import it.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import yaml
from pydantic import Field

from ssa_sim.atomic import atomic_dir
from ssa_sim.config import StrictModel, load_yaml, parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.rng import child_rng
from ssa_sim.sweep.backend import Backend


class ToySSA(StrictModel):
    tau_b: float = 0.1
    tau_all: float = 0.3


class ToyExperiment(StrictModel):
    name: str = "toy"
    seed: int = 0
    vehicle: str = "helicopter"
    use_state: bool = True
    path: str = "simple"
    duration_s: float = Field(default=10.0, gt=0)
    sleep_s: float = Field(default=0.0, ge=0)
    fail: bool = False
    die: bool = False  # kill the worker process mid-run (SIGKILL), every attempt
    log_dir: str | None = None
    ssa: ToySSA = Field(default_factory=ToySSA)


def apply_overrides(data: dict, overrides: Sequence[str], source: str | Path) -> dict:
    """Set "dotted.key=value" (value parsed as YAML) in a nested dict; the model rejects unknown keys."""
    data = json.loads(json.dumps(data))  # deep copy of plain YAML data
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise ConfigError(source, None, f"override {item!r} is not dotted.key=value")
        node = data
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ConfigError(source, key, "not a mapping")
        node[parts[-1]] = yaml.safe_load(text)
    return data


def load_toy(path: Path, overrides: Sequence[str] = ()) -> ToyExperiment:
    data = load_yaml(path) or {}
    return parse_model(ToyExperiment, apply_overrides(data, overrides, path), path)


def toy_hash(cfg: ToyExperiment) -> str:
    return hashlib.sha256(json.dumps(cfg.model_dump(), sort_keys=True).encode()).hexdigest()


def toy_to_dict(cfg: ToyExperiment) -> dict:
    return cfg.model_dump()


def toy_run(cfg: ToyExperiment, out_dir: Path, *, video: bool = False, progress: bool = False) -> dict:
    """A fake flight: a deterministic height trace from the seed; writes summary.json + trajectory.csv."""
    if cfg.log_dir:
        with open(Path(cfg.log_dir) / "attempts.txt", "a", encoding="utf-8") as f:
            f.write(f"{toy_hash(cfg)[:12]} {os.getpid()}\n")
    t_start = time.perf_counter()
    with atomic_dir(out_dir) as tmp:  # opened first, as the real run does: a killed run leaves it behind
        if cfg.sleep_s:
            time.sleep(cfg.sleep_s)
        if cfg.fail:
            raise RuntimeError("toy run asked to fail")
        if cfg.die:
            os.kill(os.getpid(), signal.SIGKILL)
        summary, rows = _fake_flight(cfg, t_start)
        (tmp / "config.yaml").write_text(yaml.safe_dump(cfg.model_dump(), sort_keys=False), encoding="utf-8")
        (tmp / "trajectory.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
        (tmp / "summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    return summary


def _fake_flight(cfg: ToyExperiment, t_start: float) -> tuple[dict, list[str]]:
    """(summary, trajectory.csv lines) of a made-up height trace drawn from the seed."""
    rng = child_rng(cfg.seed, "toy.height")
    t = np.arange(0.0, cfg.duration_s, 0.1)
    climb = 20.0 if cfg.use_state else 60.0
    z = 10.0 + climb * (1 - np.exp(-t / 5.0)) + rng.normal(0.0, 0.5, t.size) + 100.0 * cfg.ssa.tau_b
    x = 10.0 * t * np.cos(0.1 * cfg.seed)
    y = 10.0 * t * np.sin(0.1 * cfg.seed)
    wall = time.perf_counter() - t_start
    summary = {
        "config_hash": toy_hash(cfg),
        "crashes": int(rng.random() < 0.3) if cfg.vehicle == "fixed_wing" else 0,
        "height_mean_m": float(z.mean()),
        "height_std_m": float(z.std()),
        "sim_time_s": float(cfg.duration_s),
        "wall_time_s": wall,
        "rtf": float(cfg.duration_s) / max(wall, 1e-9),
        "waypoints_reached": 2,
        "completed": True,
    }
    rows = ["time_s,x_m,y_m,z_m"] + [
        f"{a:.3f},{b:.4f},{c:.4f},{d:.4f}" for a, b, c, d in zip(t, x, y, z, strict=True)
    ]
    return summary, rows


TOY_BACKEND = Backend(load=load_toy, config_hash=toy_hash, to_dict=toy_to_dict, run=toy_run)


def renderer_cache_size() -> int:
    """How many renderers this process has built and cached (for tests, via client.run on workers)."""
    import sys

    mod = sys.modules.get("ssa_sim.render.renderer")
    return len(getattr(mod, "_CACHE", {})) if mod is not None else 0


def environ_get(name: str) -> str | None:
    """os.environ.get in the calling process (a bound os.environ.get would pickle the caller's copy)."""
    return os.environ.get(name)
