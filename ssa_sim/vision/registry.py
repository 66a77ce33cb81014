"""The segmenter registry: an experiment's `segmenter:` -> an object with `segment_frame(frame)`.

    segmenter: bf_tree                           # numpy backend (the reference)
    segmenter: {name: bf_tree, backend: numpy}   # the reference walk (default: c, its C99 export, bit-exact)
    segmenter: ground_truth                      # the renderer's own sky mask

Every name in `ssa_sim.vision.segmenter.MODEL_NAMES` is registered for both backends; `ground_truth`
needs no model. `register_segmenter(name, factory, settings_model=None)` adds a user's own
(examples/custom_segmenter.py). A factory takes the `SegmenterConfig` and returns a segmenter; built
segmenters are cached per process.

Settings: an entry may declare `settings_model` (a ssa_sim.config.StrictModel subclass); the experiment
gives its values under `segmenter: {name: ..., settings: {...}}`, validated at load (a bad value names the
file and `segmenter.settings.<field>`), and the factory receives them parsed, as `settings=`.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable
from typing import Any, Literal, Protocol

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel, parse_model
from ssa_sim.errors import ConfigError

Backend = Literal["numpy", "c"]


class FrameSegmenter(Protocol):
    name: str

    def segment_frame(self, frame: Any) -> tuple[np.ndarray, np.ndarray | None]:
        """frame (rgb (H, W, 3) uint8, sky_mask) -> (sky bool (H, W), leaf uncertainty float32 or None)."""
        ...


class SegmenterConfig(StrictModel):
    """Which segmenter the loop runs; `segmenter: NAME` is short for `{name: NAME}`."""

    name: str = "bf_tree"
    backend: Backend = "c"  # bit-exact with "numpy" (tests/vision), ~6x faster
    m: float | None = Field(None, ge=-5.0, le=5.0)  # threshold shift; None = the model's operating point
    # the entry's own settings (its settings_model), checked at load; left out of config.yaml when empty
    settings: dict[str, Any] = Field(default_factory=dict)


class GroundTruth:
    """The renderer's exact sky mask (no segmentation error): the upper bound of every segmenter."""

    name = "ground_truth"

    def segment_frame(self, frame) -> tuple[np.ndarray, None]:
        return frame.sky_mask, None


class TreeSegmenter:
    """A shipped tree, walked by numpy/sklearn (`backend="numpy"`) or by its C export (`"c"`)."""

    def __init__(self, name: str, backend: Backend = "numpy", m: float | None = None):
        from ssa_sim.vision.segmenter import load_segmenter

        ref = load_segmenter(name, m=m)
        self.name = ref.name
        self.backend = backend
        if backend == "c":
            from ssa_sim.vision.cgen.csegmenter import CSegmenter

            self._impl = CSegmenter.build(ref.tree, ref.name, m=ref.m)
        else:
            self._impl = ref

    def segment_frame(self, frame) -> tuple[np.ndarray, np.ndarray]:
        return self._impl.segment(frame.rgb)

    def segment(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self._impl.segment(rgb)


SEGMENTERS: dict[str, Callable[..., FrameSegmenter]] = {}
SETTINGS_MODELS: dict[str, type[StrictModel]] = {}  # the entries that take settings


def register_segmenter(
    name: str, factory: Callable[..., FrameSegmenter], settings_model: type[StrictModel] | None = None
) -> None:
    """Add (or replace) a segmenter; `factory(cfg)` builds it from its experiment config, or
    `factory(cfg, settings=...)` with `cfg.settings` parsed as `settings_model` when there is one."""
    SEGMENTERS[name] = factory
    if settings_model is None:
        SETTINGS_MODELS.pop(name, None)
    else:
        SETTINGS_MODELS[name] = settings_model
    _cached.cache_clear()


def _register_shipped() -> None:
    from ssa_sim.vision.segmenter import ALIASES, MODEL_NAMES

    register_segmenter("ground_truth", lambda cfg: GroundTruth())
    for name in (*MODEL_NAMES, *ALIASES):
        register_segmenter(name, lambda cfg: TreeSegmenter(cfg.name, cfg.backend, cfg.m))


def parse_settings(cfg: SegmenterConfig, source: Any = None, field: str = "segmenter") -> StrictModel | None:
    """`cfg.settings` as its entry's settings_model (None when the entry has none); ConfigError naming
    `<field>.settings.<key>` for a bad value, or settings given to an entry that takes none."""
    model = SETTINGS_MODELS.get(cfg.name)
    if model is None:
        if cfg.settings:
            raise ConfigError(source, f"{field}.settings", f"segmenter {cfg.name!r} takes no settings")
        return None
    return parse_model(model, cfg.settings, source, prefix=f"{field}.settings")


def check_segmenter(cfg: SegmenterConfig, source: Any = None, field: str = "segmenter") -> None:
    """ConfigError naming `field` when the segmenter is not registered or its settings do not parse."""
    if cfg.name not in SEGMENTERS:
        raise ConfigError(source, field, f"unknown segmenter {cfg.name!r} (one of {', '.join(SEGMENTERS)})")
    parse_settings(cfg, source, field)


@functools.lru_cache(maxsize=16)
def _cached(key: str) -> FrameSegmenter:
    # keyed by the config's JSON: `settings` is a dict, so the frozen config itself is not hashable
    cfg = SegmenterConfig.model_validate_json(key)
    settings = parse_settings(cfg)
    factory = SEGMENTERS[cfg.name]
    return factory(cfg) if settings is None else factory(cfg, settings=settings)


_register_shipped()


def make_segmenter(cfg: SegmenterConfig | str) -> FrameSegmenter:
    """The segmenter `cfg` names, built once per process (the trees are stateless per frame)."""
    if isinstance(cfg, str):
        cfg = SegmenterConfig(name=cfg)
    check_segmenter(cfg)
    return _cached(json.dumps(cfg.model_dump(mode="json"), sort_keys=True))
