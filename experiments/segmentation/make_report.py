"""Regenerate the figures and tables of docs/segmentation.md from the shipped trees.

    .venv/bin/python experiments/segmentation/make_report.py [--data-root ../shared/data/sky] [--out results/segmentation]

Scores every method on the held-out test splits (CamVid test = sequences 0001TP + Seq05VD, none of whose
frames is used for training; ADE20K val), copies the plots to docs/img/seg_*.png, draws the BF-tree
(Figure 2 analogue) and prints the tables (Table 1 analogue, metrics) as markdown.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from ssa_sim.vision.datasets import read_mask_folder  # noqa: E402
from ssa_sim.vision.evaluate import evaluate, format_table, write_report  # noqa: E402
from ssa_sim.vision.features.spec import FEATURE_NAMES  # noqa: E402
from ssa_sim.vision.segmenter import MODEL_NAMES, load_segmenter  # noqa: E402
from ssa_sim.vision.trees.plot import draw_tree  # noqa: E402

SPLITS = {"camvid_test": "camvid/test", "ade20k_val": "ade20k_sky/val"}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--data-root", default=str(ROOT / ".." / "shared" / "data" / "sky"))
    ap.add_argument("--out", default=str(ROOT / "results" / "segmentation"))
    args = ap.parse_args()
    img = ROOT / "docs" / "img"
    img.mkdir(parents=True, exist_ok=True)
    segs = {n: load_segmenter(n) for n in MODEL_NAMES}
    print("## Table 1 analogue\n\n| tree | features used | leaves | depth |\n|---|---|---|---|")
    for n, s in segs.items():
        used = ", ".join(f"{FEATURE_NAMES[i]} ({i})" for i in s.used_ids)
        print(f"| {n} | {used} | {s.tree.n_leaves_} | {s.tree.tree_.depth()} |")
    draw_tree(segs["bf_tree"].tree, img / "seg_bf_tree.png", "BF-tree")
    draw_tree(segs["full_tree"].tree, img / "seg_full_tree.png", "full tree")
    for tag, rel in SPLITS.items():
        samples = read_mask_folder(Path(args.data_root) / rel)
        res = evaluate(((s.name, s.rgb, s.mask) for s in samples), segmenters=segs, total=len(samples))
        out = Path(args.out) / tag
        metrics = write_report(res, out, title=tag)
        sub = json.loads((out / "metrics_sky25.json").read_text())
        print(f"\n## {tag}: {len(samples)} images, {int(res.subset(0.25).sum())} with > 25 % sky\n")
        print(format_table(metrics))
        print(f"\nimages with > 25 % sky:\n\n{format_table(sub)}")
        for f in ("pr_all", "pr_sky25", "sky_hist"):
            if (out / f"{f}.png").is_file():
                shutil.copy(out / f"{f}.png", img / f"seg_{tag}_{f}.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
