"""The worst frames of a mask folder for one tree: image, mask, the tree, Otsu-blue (docs/segmentation.md).

    .venv/bin/python experiments/segmentation/flight_failures.py ../shared/data/sky/horizon_uav/val \
        experiments/segmentation/figures/flight_fail_horizon_val.png [--tree flight_tree] [--rows 4]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from ssa_sim.vision.baselines import otsu_blue  # noqa: E402
from ssa_sim.vision.datasets import IGNORE, SKY, read_mask_folder  # noqa: E402
from ssa_sim.vision.evaluate import confusion, scores  # noqa: E402
from ssa_sim.vision.segmenter import load_segmenter  # noqa: E402


def iou(pred: np.ndarray, mask: np.ndarray) -> float:
    return scores(confusion(pred, mask))["iou"] or 0.0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("out")
    ap.add_argument("--tree", default="flight_tree")
    ap.add_argument("--rows", type=int, default=4)
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    seg = load_segmenter(args.tree)
    rows = []
    for s in read_mask_folder(args.folder, size=120):
        pred = seg.segment(s.rgb)[0].astype(bool)
        rows.append((iou(pred, s.mask), s, pred, otsu_blue(s.rgb).astype(bool)))
    rows.sort(key=lambda r: r[0])
    fig, axes = plt.subplots(args.rows, 4, figsize=(8, 2.1 * args.rows), squeeze=False)
    for ax_row, (v, s, pred, ots) in zip(axes, rows[: args.rows]):
        mask = np.where(s.mask == IGNORE, 0.5, (s.mask == SKY).astype(float))
        panels = [(s.rgb, s.name[:28]), (mask, "mask (grey: unlabelled)"),
                  (pred, f"{args.tree} IoU {v:.2f}"), (ots, f"otsu_blue IoU {iou(ots, s.mask):.2f}")]  # fmt: skip
        for ax, (img, title) in zip(ax_row, panels):
            ax.imshow(img, cmap="gray", vmin=0, vmax=1) if img.ndim == 2 else ax.imshow(img)
            ax.set_title(title, fontsize=7)
            ax.axis("off")
    fig.tight_layout()
    from ssa_sim.atomic import atomic_file

    with atomic_file(args.out) as tmp:
        fig.savefig(tmp, dpi=90)
    print(f"wrote {args.out}: the {args.rows} worst of {len(rows)} frames for {args.tree}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
