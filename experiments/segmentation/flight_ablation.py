"""What each data set and feature group adds to the flight trees (issue #11), on validation splits.

    python experiments/segmentation/flight_ablation.py --out /work/results_h1/ablation.json

Variants of experiments/segmentation/train_flight_trees.yaml (same seed, sampling, min_leaf; no
calibration: every tree at m = 0): the data sets dropped one group at a time (shares rescaled to sum to 1),
and the candidate features restricted to the paper's 34 plus one group of flight features. Scored by sky
IoU on camvid/val, labelme_facade/val, horizon_uav/val and the ADE20K train images with sky. No test split
is read. The shipped configuration was fixed before this ran; nothing here chose it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from ssa_sim.atomic import write_text  # noqa: E402
from ssa_sim.vision.training import config as TC  # noqa: E402
from ssa_sim.vision.training import train as T  # noqa: E402

GROUPS = {
    "frame": [*range(35, 45), 63, 64, 65],  # Otsu-, top-row- and percentile-relative, separability
    "context": [*range(45, 56), 59],  # box means at 9/17/33, smoothed Otsu, pixel vs 33x33 surround
    "haze": [56, 57, 58],  # local std, chroma, chroma mean
    "column": [60, 61, 62, 66, 67, 68],  # Otsu ground above, Otsu horizon
}
VAL = {
    "camvid_val": {"path": "camvid/val"},
    "labelme_val": {"path": "labelme_facade/val"},
    "horizon_val": {"path": "horizon_uav/val"},
    "ade20k_train_sky": {"path": "ade20k_sky/train", "sky_images_only": True},
}


def variants(cfg: TC.TrainConfig):
    yield "shipped (all data, all features)", cfg.sources, None
    for drop in (["horizon_train"], ["labelme_train"], ["horizon_train", "labelme_train"]):
        kept = {k: v for k, v in cfg.sources.items() if k not in drop}
        total = sum(v.share for v in kept.values())
        yield f"without {' + '.join(drop)}", {k: v.model_copy(update={"share": v.share / total}) for k, v in kept.items()}, None
    yield "paper 34 features only", cfg.sources, []
    for g in GROUPS:
        yield f"paper 34 + {g}", cfg.sources, GROUPS[g]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=str(ROOT / "experiments/segmentation/train_flight_trees.yaml"))
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    base = TC.load_config(args.config)
    droot = (ROOT / base.data_root).resolve()
    val = T.load_sources(base, droot, Path(args.config), {k: TC.SourceConfig(**v) for k, v in VAL.items()}, "val")
    rows = []
    for label, sources, extra in variants(base):
        trees = {"flight_tree": TC.TreeSpec(features="flight")} if extra is None else {"flight_tree": TC.TreeSpec(features=[*range(1, 35), *extra])}
        if extra is None:
            trees["flight_bf_tree"] = base.trees["flight_bf_tree"]
        cfg = base.model_copy(update={"sources": sources, "trees": trees, "calibration": None})
        X, y, _, _ = T._prepare(cfg, droot, Path(args.config), cfg.sources, "sources")
        for name, (tree, _, acc) in T._fit(cfg, X, y, False, label).items():
            ious = {k: round(v[0], 4) for k, v in T.source_ious(tree, val, [0.0]).items()}
            rows.append({"variant": label, "tree": name, "leaves": tree.n_leaves_, "holdout_accuracy": acc, "used": tree.used_feature_ids(), "iou": ious})
            print(label, name, tree.n_leaves_, ious, flush=True)
    write_text(args.out, json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
