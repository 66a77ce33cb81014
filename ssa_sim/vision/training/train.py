"""Training the paper's four trees from labelled mask folders (`python -m ssa_sim train-tree`).

Pipeline (paper section 3.1): read the training folders with the paper's 120x120 resize-crop, optionally
add augmented copies (augment.py: roll rotation, exposure, haze), sample 250,000 labelled pixels at random
locations (all 34 features, the same pixels for every tree), keep 90 % for learning and 10 % as J48's
first-impression test set, learn each tree (J48Tree) on its feature subset and write the JSON models.
Everything random comes from `child_rng(seed, name)`: same config, same trees, bit for bit.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ssa_sim.atomic import write_text
from ssa_sim.errors import ConfigError
from ssa_sim.rng import child_rng
from ssa_sim.vision import augment as A
from ssa_sim.vision.datasets import IGNORE, name_group, read_mask_folder, sample_pixels, sequence_prefix
from ssa_sim.vision.evaluate import confusion, scores
from ssa_sim.vision.features.compute import compute_features
from ssa_sim.vision.features.spec import FEATURE_NAMES
from ssa_sim.vision.segmenter import Segmenter
from ssa_sim.vision.training.config import (
    AugmentConfig,
    TrainConfig,
    TreeSpec,
    check_gates,
    feature_set,
    sample_ids,
)
from ssa_sim.vision.trees.j48 import J48Tree

log = logging.getLogger(__name__)


def project_root(start: Path) -> Path:
    for p in [start, *start.parents]:
        if (p / "pyproject.toml").is_file():
            return p
    return Path.cwd()


def load_sources(
    cfg: TrainConfig, root: Path, source: str | Path, sources: dict | None = None, where: str = "sources"
) -> dict[str, list]:
    """{source name: [LabelledImage]} pre-processed to cfg.size."""
    out = {}
    for name, sc in (cfg.sources if sources is None else sources).items():
        folder = Path(sc.path)
        if not folder.is_absolute():
            folder = root / folder
        if not folder.is_dir():
            raise ConfigError(source, f"{where}.{name}.path", f"folder not found: {folder}")
        imgs = read_mask_folder(folder, size=cfg.size)
        if sc.prefixes is not None:
            imgs = [s for s in imgs if sequence_prefix(s.name) in set(sc.prefixes)]
        if sc.groups is not None:
            imgs = [s for s in imgs if name_group(s.name) in set(sc.groups)]
        imgs = imgs[sc.offset :: sc.stride]
        if sc.sky_images_only:
            imgs = [s for s in imgs if np.any(s.mask == 255)]
        if not imgs:
            raise ConfigError(source, f"{where}.{name}", "no images left after the prefix / stride filter")
        out[name] = imgs
        log.info("source %s: %d images from %s", name, len(imgs), folder)
    return out


def augment_images(images: list, cfg: AugmentConfig, rng: np.random.Generator) -> list:
    """`cfg.copies` augmented copies of each image (augment.augment_set without the originals)."""
    params = A.AugmentParams(
        max_roll_rad=float(np.deg2rad(cfg.max_roll_deg)),
        max_ev=cfg.max_ev,
        max_haze=cfg.max_haze,
        max_wb=cfg.max_wb,
        p_roll=cfg.p_roll,
        p_exposure=cfg.p_exposure,
        p_haze=cfg.p_haze,
        p_wb=cfg.p_wb,
    )
    return A.augment_set(images, cfg.copies, rng, params)[len(images) :]


def sample_training_pixels(
    cfg: TrainConfig,
    data: dict[str, list],
    sources: dict | None = None,
    shares: dict | None = None,
    stream: str = "vision.sample",
) -> tuple[np.ndarray, np.ndarray, dict]:
    """Pixel samples of `sample_ids(cfg)` over the sources (shares honoured), plus a description.
    `shares` ({source: share}) replaces the sources' own; `stream` names the random streams."""
    ids = sample_ids(cfg)
    n_lab = {k: sum(int(np.count_nonzero(s.mask != IGNORE)) for s in v) for k, v in data.items()}
    srcs = sources if sources is not None else cfg.sources
    if shares is not None:
        fixed = {k: shares[k] for k in data}
    else:
        fixed = {k: srcs[k].share for k in data if srcs[k].share is not None}
    rest = [k for k in data if k not in fixed]
    left = 1.0 - sum(fixed.values())
    if left < -1e-9 or (rest and left <= 0):
        raise ConfigError("train config", "sources", "the shares add up to more than 1")
    tot_rest = sum(n_lab[k] for k in rest)
    share = dict(fixed)
    for k in rest:
        share[k] = left * n_lab[k] / tot_rest
    Xs, ys, desc = [], [], {}
    for k, imgs in data.items():
        n = int(round(cfg.n_pixels * share[k]))
        X, y = sample_pixels(imgs, ids, n, rng=child_rng(cfg.seed, f"{stream}.{k}"))
        Xs.append(X)
        ys.append(y)
        desc[k] = {
            "images": len(imgs),
            "pixels": int(len(y)),
            "sky_fraction": float(np.mean(y)) if len(y) else 0.0,
        }
    X = np.concatenate(Xs)
    y = np.concatenate(ys).astype(np.int64)
    perm = child_rng(cfg.seed, f"{stream}.shuffle" if stream != "vision.sample" else "vision.shuffle")
    perm = perm.permutation(len(y))
    return X[perm], y[perm], desc


def _load(cfg: TrainConfig, droot: Path, config_path: Path, sources: dict, where: str) -> tuple[dict, dict]:
    """Load and augment one set of training sources -> ({source: images}, augmented counts)."""
    data = load_sources(cfg, droot, config_path, sources, where)
    aug_desc = {}
    if cfg.augment.copies > 0:
        for k in list(data):
            if cfg.augment.sources is None or k in cfg.augment.sources:
                extra = augment_images(data[k], cfg.augment, child_rng(cfg.seed, f"vision.augment.{k}"))
                data[k] = data[k] + extra
                aug_desc[k] = len(extra)
    return data, aug_desc


def _prepare(cfg: TrainConfig, droot: Path, config_path: Path, sources: dict, where: str) -> tuple:
    """Load, augment and sample one set of training sources -> (X, y, description, augmented counts)."""
    data, aug_desc = _load(cfg, droot, config_path, sources, where)
    X, y, desc = sample_training_pixels(cfg, data, sources)
    return X, y, desc, aug_desc


def _gate_sides(cfg: TrainConfig, name: str, data: dict, sources: dict, source: str, where: str) -> list:
    """[(X, y, description)] of the left (x <= threshold) and right side of a gated tree (check_gates passed)."""
    g = cfg.trees[name].gate
    t = np.float32(g.threshold)
    up = {k: [compute_features(s.rgb, [g.feature])[0, 0, 0] > t for s in v] for k, v in data.items()}
    right = {k: [s for s, u in zip(v, up[k], strict=True) if u] for k, v in data.items()}
    left = {k: [s for s, u in zip(v, up[k], strict=True) if not u] for k, v in data.items()}
    chosen, rest = (right, left) if g.side == "above" else (left, right)
    rest = {k: v for k, v in rest.items() if v}
    chosen = {k: chosen[k] for k in g.sources if chosen.get(k)}
    if not chosen or not rest:
        raise ConfigError(source, f"trees.{name}.gate.threshold",
                          f"no training frame of {where} on one side of the gate")  # fmt: skip
    shares = {k: g.sources[k] / sum(g.sources[j] for j in chosen) for k in chosen}
    # Random streams named by the side of the test (x <= t is "below"), the rest side first.
    names = ("below", "above") if g.side == "above" else ("above", "below")
    a = sample_training_pixels(cfg, rest, sources, stream=f"vision.gate.{name}.{names[0]}")
    b = sample_training_pixels(cfg, chosen, sources, shares=shares, stream=f"vision.gate.{name}.{names[1]}")
    return [a, b] if g.side == "above" else [b, a]


def _n_hold(cfg: TrainConfig, y: np.ndarray) -> int:
    return int(round(cfg.holdout_fraction * len(y)))


def _fit_one(cfg: TrainConfig, spec: TreeSpec, ids: list, X: np.ndarray, y: np.ndarray, cols: list):
    """(J48Tree, holdout accuracy) learned on 1 - holdout_fraction of the rows X[:, cols]."""
    n_hold = _n_hold(cfg, y)
    min_leaf = cfg.min_leaf if spec.min_leaf is None else spec.min_leaf
    tree = J48Tree(confidence=cfg.confidence, min_leaf=min_leaf, feature_ids=ids, random_state=cfg.seed)
    tree.fit(X[n_hold:, cols], y[n_hold:])
    return tree, tree.predict(X[:n_hold, cols]) == y[:n_hold]


def _fit(
    cfg: TrainConfig,
    X: np.ndarray,
    y: np.ndarray,
    progress: bool,
    label: str,
    data: dict | None = None,
    sources: dict | None = None,
    source: str = "train config",
    where: str = "sources",
) -> dict:
    """{tree name: (J48Tree, feature ids, holdout accuracy)} learned on 1 - holdout_fraction of X.
    A gated tree (TreeSpec.gate) samples its own pixels from `data`, the loaded images of `where`."""
    gated = [name for name, spec in cfg.trees.items() if spec.gate is not None]
    if gated and data is None:
        raise ConfigError(source, f"trees.{gated[0]}.gate", "a gated tree needs the training images")
    srcs = sources if sources is not None else cfg.sources
    all_sides = {name: _gate_sides(cfg, name, data, srcs, source, where) for name in gated}
    out = {}
    col_of = {fid: k for k, fid in enumerate(sample_ids(cfg))}
    for name, spec in tqdm(cfg.trees.items(), desc=label, unit="tree", disable=not progress):
        ids = feature_set(spec)
        cols = [col_of[i] for i in ids]
        if spec.gate is None:
            tree, right = _fit_one(cfg, spec, ids, X, y, cols)
        else:
            sides = all_sides[name]
            parts = [_fit_one(cfg, spec, ids, Xs, ys, cols) for Xs, ys, _ in sides]
            right = np.concatenate([p[1] for p in parts])
            tree = J48Tree.gated(ids.index(spec.gate.feature), spec.gate.threshold, parts[0][0], parts[1][0],
                                 np.concatenate([Xs[_n_hold(cfg, ys):, cols] for Xs, ys, _ in sides]))  # fmt: skip
            tree.training_ = {"gate": {**spec.gate.model_dump(), "samples": [d for _, _, d in sides]}}
        out[name] = (tree, ids, float(np.mean(right)) if right.size else None)
    return out


def source_ious(tree, sources: dict, m_grid) -> dict[str, list[float]]:
    """{source: [sky IoU over that source's images of the tree with its thresholds shifted by m, for each m
    of m_grid]} (pixels marked 128 excluded; an empty union counts 0)."""
    segs = [Segmenter(tree, m=m) for m in m_grid]
    ids = segs[0].used_ids
    out = {}
    for src, imgs in sources.items():
        counts = np.zeros((len(segs), 4), np.int64)
        for s in imgs:
            h, w = s.mask.shape
            feats = compute_features(s.rgb, ids).reshape(h * w, len(ids))
            for j, seg in enumerate(segs):
                counts[j] += confusion(seg.classify_features(feats).reshape(h, w), s.mask)
        out[src] = [scores(c)["iou"] or 0.0 for c in counts]
    return out


def calibrate(cfg: TrainConfig, droot: Path, config_path: Path, progress: bool) -> dict:
    """{tree name: {"operating_m": m, "table": [[m, mean IoU, {fold/source: IoU}], ...]}} (CalibrationConfig)."""
    cal = cfg.calibration
    folds = [(cal.train_sources, cal.val_sources, "calibration")]
    folds += [
        (f.train_sources, f.val_sources, f"calibration.extra_folds.{k}")
        for k, f in enumerate(cal.extra_folds)
    ]
    per_src: dict[str, dict[str, list[float]]] = {name: {} for name in cfg.trees}
    for k, (train_sources, val_sources, where) in enumerate(folds):
        data, _ = _load(cfg, droot, config_path, train_sources, f"{where}.train_sources")
        X, y, _ = sample_training_pixels(cfg, data, train_sources)
        fitted = _fit(cfg, X, y, progress, f"calibrate fold {k}", data, train_sources, str(config_path),
                      f"{where}.train_sources")  # fmt: skip
        val = load_sources(cfg, droot, config_path, val_sources, f"{where}.val_sources")
        for name, (tree, _, _) in fitted.items():
            for src, ious in source_ious(tree, val, cal.m_grid).items():
                per_src[name][src if k == 0 else f"fold{k}.{src}"] = ious
    out = {}
    for name, table in per_src.items():
        mean = np.mean([table[k] for k in table], axis=0)
        # Best mean IoU; ties to the smallest |m| (closest to the learned tree).
        best = max(range(len(cal.m_grid)), key=lambda j: (round(float(mean[j]), 6), -abs(cal.m_grid[j])))
        out[name] = {
            "operating_m": float(cal.m_grid[best]),
            "table": [
                [float(m), round(float(mean[j]), 4), {s: round(v[j], 4) for s, v in table.items()}]
                for j, m in enumerate(cal.m_grid)
            ],
        }
        log.info(
            "%s: operating point m = %.2f (validation mean IoU %.3f; at m = 0: %s)",
            name,
            cal.m_grid[best],
            mean[best],
            f"{mean[cal.m_grid.index(0.0)]:.3f}" if 0.0 in cal.m_grid else "n/a",
        )
    return out


def train_trees(
    cfg: TrainConfig,
    config_path: str | Path,
    out_dir: str | Path,
    data_root: str | Path | None = None,
    progress: bool = True,
) -> dict:
    """Train every tree of `cfg` (after choosing operating points if configured); write
    `<out_dir>/<name>.json` and `<out_dir>/training_summary.json`; return the summary."""
    t0 = time.time()
    config_path = Path(config_path)
    root = project_root(config_path.resolve().parent)
    droot = Path(data_root) if data_root is not None else Path(cfg.data_root)
    if not droot.is_absolute():
        droot = root / droot
    check_gates(cfg, config_path)
    cal = calibrate(cfg, droot, config_path, progress) if cfg.calibration is not None else {}
    data, aug_desc = _load(cfg, droot, config_path, cfg.sources, "sources")
    X, y, desc = sample_training_pixels(cfg, data, cfg.sources)
    fitted = _fit(cfg, X, y, progress, "train-tree", data, cfg.sources, str(config_path))
    n_hold = _n_hold(cfg, y)
    summary = {
        "samples": desc,
        "augmented_copies": aug_desc,
        "n_train": int(len(y) - n_hold),
        "n_holdout": n_hold,
        "trees": {},
    }
    for name, (tree, ids, acc) in fitted.items():
        tree.operating_m_ = cal.get(name, {}).get("operating_m", 0.0)
        info = {
            "config": str(config_path),
            "seed": cfg.seed,
            "sources": desc,
            "augmented_copies": aug_desc,
            "n_pixels": cfg.n_pixels,
            "holdout_fraction": cfg.holdout_fraction,
            "holdout_accuracy": acc,
        }
        if name in cal:
            info["calibration"] = cal[name]
        tree.save(
            Path(out_dir) / f"{name}.json",
            name=name,
            feature_names=[FEATURE_NAMES[i] for i in ids],
            training=info,
        )
        summary["trees"][name] = {
            "used_features": tree.used_feature_ids(),
            "used_names": [FEATURE_NAMES[i] for i in tree.used_feature_ids()],
            "leaves_grown": tree.n_leaves_grown_,
            "leaves": tree.n_leaves_,
            "depth": tree.tree_.depth(),
            "holdout_accuracy": acc,
            "operating_m": tree.operating_m_,
        }
        log.info(
            "%s: %d leaves (grown %d), features %s, holdout accuracy %s",
            name,
            tree.n_leaves_,
            tree.n_leaves_grown_,
            tree.used_feature_ids(),
            acc,
        )
    summary["seconds"] = round(time.time() - t0, 1)
    write_text(Path(out_dir) / cfg.summary_name, json.dumps(summary, indent=1) + "\n")
    return summary
