"""The training configuration (`train-tree`'s YAML): sources, augmentation, trees, calibration folds."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field

from ssa_sim.config import StrictModel, load_model
from ssa_sim.errors import ConfigError
from ssa_sim.vision.features.spec import (
    ALL_FEATURES,
    BF_FEATURES,
    FEATURE_NAMES,
    FLIGHT_BF_FEATURES,
    FLIGHT_FEATURES,
    HSV_FEATURES,
    NO_Y_FEATURES,
    OTSU_ETA,
    OTSU_STRAIGHT,
    PERCENTILE,
)

FEATURE_SETS = ("all", "hsv", "no_y", "bf")


class SourceConfig(StrictModel):
    """One mask folder. `prefixes`: keep only names with these sequence prefixes (CamVid leakage).
    `share`: fraction of the sampled pixels drawn from this source (None: in proportion to its pixels)."""

    path: str
    prefixes: list[str] | None = None
    # Keep only names of these groups (datasets.name_group: a Horizon-UAV clip, a LabelMe folder, a CamVid
    # sequence): validation folds that never split a clip.
    groups: list[str] | None = None
    share: float | None = Field(default=None, gt=0, le=1)
    stride: int = Field(default=1, ge=1)  # keep every stride-th image (sorted by name) ...
    offset: int = Field(default=0, ge=0)  # ... starting at this one (validation splits of the training data)
    # Keep only images with at least one sky pixel (validation sources standing for an outdoor test
    # domain: ADE20K val is outdoor scenes, ADE20K train is 63 % indoor negatives).
    sky_images_only: bool = False


class AugmentConfig(StrictModel):
    """Augmented copies added to the training images before sampling (augment.AugmentParams)."""

    copies: int = Field(default=0, ge=0, le=10)  # augmented copies per training image (0: off)
    max_roll_deg: float = Field(default=45.0, ge=0, le=180)  # roll drawn in [-max, max] degrees
    max_ev: float = Field(default=1.0, ge=0, le=4)  # exposure change in [-max, max] stops
    max_haze: float = Field(default=0.5, ge=0, le=1)  # haze strength in [0, max]
    max_wb: float = Field(default=0.15, ge=0, le=1)  # log2 white-balance gain per channel in [-max, max]
    p_roll: float = Field(default=0.5, ge=0, le=1)
    p_exposure: float = Field(default=0.5, ge=0, le=1)
    p_haze: float = Field(default=0.3, ge=0, le=1)
    p_wb: float = Field(default=0.3, ge=0, le=1)
    sources: list[str] | None = None  # sources to augment (None: all)


class GateSpec(StrictModel):
    """A root test forced on a frame-level feature (one value per frame): the frames on `side` of
    `threshold` learn their subtree from `sources` only ({source: share}), the others from all sources
    as usual. Why: street photographs teach that grey or textured is a wall, which is wrong in a UAV's
    frame, and a frame statistic tells the two apart (docs/segmentation.md, "The gated flight tree")."""

    feature: int
    threshold: float
    side: Literal["above", "below"] = "above"
    sources: dict[str, float]


class TreeSpec(StrictModel):
    features: Literal["all", "hsv", "no_y", "bf", "flight", "flight_bf"] | list[int]
    min_leaf: int | None = Field(default=None, ge=1)  # None: the config's min_leaf
    gate: GateSpec | None = None


class FoldConfig(StrictModel):
    """One more calibration fold: learn on `train_sources`, score on `val_sources`."""

    train_sources: dict[str, SourceConfig]
    val_sources: dict[str, SourceConfig]


class CalibrationConfig(StrictModel):
    """Choice of each tree's operating point m on validation splits of the TRAINING data.

    Trees are learned (same settings) on `train_sources`, scored over `m_grid` on `val_sources` (and
    likewise for every fold of `extra_folds`); the m with the best mean sky IoU over all (fold,
    validation source) pairs becomes `operating_m` of the final trees, which are then learned on all of
    `sources`. The test splits are never used.
    """

    train_sources: dict[str, SourceConfig]
    val_sources: dict[str, SourceConfig]
    extra_folds: list[FoldConfig] = []
    m_grid: list[float] = [round(-1.0 + 0.1 * k, 1) for k in range(16)]  # -1.0 .. 0.5


class TrainConfig(StrictModel):
    seed: int = 2009
    data_root: str = "../shared/data/sky"  # relative to the project root (the folder of pyproject.toml)
    size: int = Field(default=120, ge=16, le=1024)
    n_pixels: int = Field(default=250_000, ge=1000)
    holdout_fraction: float = Field(default=0.1, ge=0.0, lt=0.9)
    confidence: float = Field(default=0.05, gt=0, le=0.5)
    min_leaf: int = Field(default=2000, ge=1)
    sources: dict[str, SourceConfig]
    augment: AugmentConfig = AugmentConfig()
    trees: dict[str, TreeSpec]
    calibration: CalibrationConfig | None = None
    summary_name: str = Field(default="training_summary.json", pattern=r"^[A-Za-z0-9_.-]+\.json$")


def feature_set(spec: TreeSpec) -> list[int]:
    """The feature numbers a tree may test."""
    if isinstance(spec.features, list):
        bad = [i for i in spec.features if i not in FEATURE_NAMES]
        if bad:
            raise ConfigError("train config", "trees.features", f"unknown feature number(s) {bad}")
        return sorted(set(int(i) for i in spec.features))
    sets = {
        "all": ALL_FEATURES,
        "hsv": HSV_FEATURES,
        "no_y": NO_Y_FEATURES,
        "bf": BF_FEATURES,
        "flight": FLIGHT_FEATURES,
        "flight_bf": FLIGHT_BF_FEATURES,
    }
    return list(sets[spec.features])


def sample_ids(cfg: TrainConfig) -> list[int]:
    """Feature columns sampled: the paper's 34 (their columns and draws as before) plus any the trees add."""
    extra = sorted({i for spec in cfg.trees.values() for i in feature_set(spec)} - set(ALL_FEATURES))
    return [*ALL_FEATURES, *extra]


def check_gates(cfg: TrainConfig, source: str | Path) -> None:
    """Each gate: a frame-level feature among its tree's, shares of known sources adding up to 1."""
    frame_level = sorted({*PERCENTILE, *OTSU_ETA, *OTSU_STRAIGHT})  # one value per frame
    for name, spec in cfg.trees.items():
        g, fld = spec.gate, f"trees.{name}.gate"
        if g is None:
            continue
        if g.feature not in frame_level:
            raise ConfigError(
                source, f"{fld}.feature", f"{g.feature} is not a frame-level feature {frame_level}"
            )
        if g.feature not in feature_set(spec):
            raise ConfigError(source, f"{fld}.feature", f"{g.feature} is not among the tree's features")
        if not g.sources or set(g.sources) - set(cfg.sources) or abs(sum(g.sources.values()) - 1.0) > 1e-9:
            raise ConfigError(
                source, f"{fld}.sources", f"shares of sources among {sorted(cfg.sources)}, adding up to 1"
            )


def load_config(path: str | Path) -> TrainConfig:
    return load_model(TrainConfig, path)
