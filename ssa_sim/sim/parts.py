"""The swappable parts of a run, built from the experiment through the registries.

The world and the renderer are cached per process (a sweep worker loads and builds them once); the
segmenter registry caches its own. Tests and users pass their own parts to `Simulation(...)` instead.
"""

from __future__ import annotations

from pathlib import Path

from ssa_sim.render.renderer import get_renderer
from ssa_sim.vehicles import make_vehicle
from ssa_sim.vision.registry import make_segmenter
from ssa_sim.world import load_world

_WORLDS: dict[tuple[str, int], object] = {}


def cached_world(path):
    """load_world(path), cached per process on (resolved path, modification time)."""
    p = Path(path).resolve()
    key = (str(p), p.stat().st_mtime_ns)
    w = _WORLDS.get(key)
    if w is None:
        w = _WORLDS[key] = load_world(p)
    return w


def build_vehicle(cfg):
    return make_vehicle(cfg.vehicle.kind, params=cfg.vehicle.parsed_params(), seed=cfg.seed)  # parsed once


def build_renderer(cfg, world):
    return get_renderer(world, cfg.camera.model(), cfg.sky, cfg.sky_seed)


def build_segmenter(cfg):
    return make_segmenter(cfg.segmenter)
