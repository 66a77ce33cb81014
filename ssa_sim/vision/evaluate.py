"""Scoring sky segmenters on labelled photographs (paper section 3.4, Figures 3-5).

For every image and method the sky-class confusion counts (tp, fp, fn, tn) are accumulated over all
labelled pixels (mask 255 sky, 0 not sky; 128 excluded). Trees are also scored with thresholds shifted by
m * sigma (m from -1 to 1; m > 0 toward precision) and baselines over their own parameter, giving
precision-recall curves; the same on images with more than 25 % sky; plus the sky-proportion histogram.

Outputs (`write_report`): metrics.json ({method: {precision, recall, iou, tp, fp, fn, tn}} at the shipped
operating point), metrics_sky25.json (the same on images with > 25 % sky), curves.json, per_image.csv,
pr_all.png (Figure 3), sky_hist.png (Figure 4), pr_sky25.png (Figure 5). Without curves (`curves=False`,
`eval-seg --no-curves`) curves.json and the two PR plots are not written.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

PAPER_TREE_METHODS = ("hsv_tree", "full_tree", "tree_without_y", "bf_tree")
FLIGHT_TREE_METHODS = ("flight_tree", "flight_bf_tree")  # issue #11: trained for the flying camera
TREE_METHODS = PAPER_TREE_METHODS + FLIGHT_TREE_METHODS
BASELINE_METHODS = ("hsv_hand", "otsu_blue", "otsu_gray", "fisher_rgb")
DEFAULT_METHODS = TREE_METHODS + BASELINE_METHODS
# Curve shifts m = -1, -0.9, ..., 1 (step 0.1, 21 points; m = 0 and the earlier step-0.2 points are
# exactly members: np.round to 3 decimals gives the same float64 for both grids).
M_VALUES = np.round(np.linspace(-1.0, 1.0, 21), 3)
SKY_SUBSET = 0.25  # Figure 5: images with more than 25 % sky


def confusion(pred: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """[tp, fp, fn, tn] (int64) of a bool sky prediction against a 0/128/255 mask (128 ignored)."""
    valid = mask != 128
    truth = mask == 255
    p = pred & valid
    tp = int(np.count_nonzero(p & truth))
    fp = int(np.count_nonzero(p)) - tp
    n_true = int(np.count_nonzero(truth))
    fn = n_true - tp
    tn = int(np.count_nonzero(valid)) - tp - fp - fn
    return np.array([tp, fp, fn, tn], np.int64)


def scores(c: Sequence[int]) -> dict:
    """precision, recall, IoU of the sky class from [tp, fp, fn, tn]; None where undefined (0 / 0)."""
    tp, fp, fn, tn = (int(v) for v in c)

    def ratio(a: int, b: int) -> float | None:
        return a / b if b > 0 else None

    return {
        "precision": ratio(tp, tp + fp),
        "recall": ratio(tp, tp + fn),
        "iou": ratio(tp, tp + fp + fn),
        "tp": tp,
        "fp": fp,
        "fn": fn,
        "tn": tn,
    }


@dataclass
class EvalResult:
    """Per-image counts. `point[m]` (n_images, 4); `curve[m]` = (params, (n_images, n_params, 4)); `curve`
    is empty when the curves were not computed."""

    names: list[str] = field(default_factory=list)
    sky_fraction: list[float] = field(default_factory=list)
    point: dict[str, list[np.ndarray]] = field(default_factory=dict)
    curve_params: dict[str, np.ndarray] = field(default_factory=dict)
    curve: dict[str, list[np.ndarray]] = field(default_factory=dict)

    def subset(self, min_sky: float) -> np.ndarray:
        return np.asarray(self.sky_fraction) > min_sky

    def metrics(self, sel: np.ndarray | None = None) -> dict:
        out = {}
        for m, rows in self.point.items():
            a = np.asarray(rows).reshape(-1, 4)
            out[m] = scores((a if sel is None else a[sel]).sum(axis=0))
        return out

    def curves(self, sel: np.ndarray | None = None) -> dict:
        out = {}
        for m, rows in self.curve.items():
            a = np.asarray(rows)
            tot = (a if sel is None else a[sel]).sum(axis=0)
            out[m] = {"param": [float(p) for p in self.curve_params[m]], "points": [scores(c) for c in tot]}
        return out


def evaluate(
    samples: Iterable[tuple[str, np.ndarray, np.ndarray]],
    methods: Sequence[str] = DEFAULT_METHODS,
    segmenters: dict | None = None,
    m_values: Sequence[float] = M_VALUES,
    curves: bool = True,
    progress: bool = True,
    total: int | None = None,
) -> EvalResult:
    """Score `methods` on (name, rgb uint8 HxWx3, mask uint8 HxW) samples.

    `segmenters` maps tree method names to `Segmenter`s (default: the shipped trees). Features are
    computed once per image for all trees together.
    """
    from tqdm import tqdm

    from ssa_sim.vision.baselines import BASELINE_DEFAULTS, BASELINE_PARAM_RANGES, BASELINES
    from ssa_sim.vision.features.compute import compute_features
    from ssa_sim.vision.segmenter import load_segmenter

    unknown = [m for m in methods if m not in TREE_METHODS and m not in BASELINES]
    if unknown:
        from ssa_sim.errors import InputError

        raise InputError(
            "--methods", None, f"unknown method(s) {', '.join(unknown)}; known: {', '.join(DEFAULT_METHODS)}"
        )
    segmenters = dict(segmenters or {})
    trees = [m for m in methods if m in TREE_METHODS]
    for t in trees:
        if t not in segmenters:
            segmenters[t] = load_segmenter(t)
    m_values = [float(v) for v in m_values] if curves else []
    shifted = {t: [segmenters[t].with_shift(v) for v in m_values] for t in trees}
    union = sorted(set(i for t in trees for i in segmenters[t].used_ids))

    res = EvalResult()
    for m in methods:
        res.point[m] = []
        if curves:
            res.curve[m] = []
            grid = m_values if m in TREE_METHODS else BASELINE_PARAM_RANGES[m]
            res.curve_params[m] = np.asarray(grid, np.float64)

    for name, rgb, mask in tqdm(samples, total=total, desc="eval-seg", unit="img", disable=not progress):
        valid = mask != 128
        n_valid = int(valid.sum())
        res.names.append(name)
        res.sky_fraction.append(float((mask == 255).sum()) / n_valid if n_valid else 0.0)
        h, w = mask.shape
        if union:
            stack = compute_features(rgb, union).reshape(h * w, len(union))
            col = {fid: k for k, fid in enumerate(union)}
        for m in methods:
            if m in TREE_METHODS:
                seg = segmenters[m]
                feats = (
                    np.ascontiguousarray(stack[:, [col[i] for i in seg.used_ids]])
                    if seg.used_ids
                    else np.zeros((h * w, 0), np.float32)
                )
                res.point[m].append(confusion(seg.classify_features(feats).reshape(h, w), mask))
                if curves:
                    res.curve[m].append(
                        np.array(
                            [confusion(s.classify_features(feats).reshape(h, w), mask) for s in shifted[m]],
                            np.int64,
                        ).reshape(-1, 4)
                    )
            else:
                fn = BASELINES[m]
                res.point[m].append(confusion(fn(rgb, BASELINE_DEFAULTS.get(m)), mask))
                if curves:
                    pts = [confusion(fn(rgb, p), mask) for p in res.curve_params[m]]
                    res.curve[m].append(np.array(pts, np.int64).reshape(-1, 4))
    return res


# --------------------------------------------------------------------------------------------------
# Reporting
# --------------------------------------------------------------------------------------------------
_STYLE = {
    "full_tree": ("tab:red", "-", "o"),
    "tree_without_y": ("tab:orange", "-", "s"),
    "bf_tree": ("tab:blue", "-", "^"),
    "hsv_tree": ("tab:green", "-", "v"),
    "hsv_hand": ("tab:green", "--", "x"),
    "otsu_blue": ("tab:purple", ":", "+"),
    "otsu_gray": ("tab:gray", ":", "+"),
    "fisher_rgb": ("tab:brown", "-.", "d"),
    "flight_tree": ("black", "-", "*"),
    "flight_bf_tree": ("tab:cyan", "-", "P"),
}


def plot_pr(curves: dict, metrics: dict, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 5), dpi=110)
    for m, cur in curves.items():
        color, ls, mk = _STYLE.get(m, ("k", "-", "."))
        pts = [
            (p["recall"], p["precision"])
            for p in cur["points"]
            if p["recall"] is not None and p["precision"] is not None
        ]
        if pts:
            r, p = zip(*pts, strict=True)
            ax.plot(r, p, ls=ls, color=color, lw=1.2, label=m)
        op = metrics.get(m)
        if op and op["recall"] is not None and op["precision"] is not None:
            ax.plot(op["recall"], op["precision"], mk, color=color, ms=7)
    ax.set_xlabel("recall (sky)")
    ax.set_ylabel("precision (sky)")
    ax.set_xlim(0, 1.01)
    ax.set_ylim(0, 1.01)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=10)
    if ax.get_legend_handles_labels()[0]:  # no curve drawn: an empty legend would only warn
        ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_sky_hist(fractions: Sequence[float], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=110)
    ax.hist(np.asarray(fractions), bins=20, range=(0, 1), color="tab:blue", edgecolor="white")
    ax.axvline(SKY_SUBSET, color="k", ls="--", lw=1)
    ax.set_xlabel("proportion of sky in the image")
    ax.set_ylabel("images")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_report(res: EvalResult, out: str | Path, title: str = "") -> dict:
    """Write all outputs into `out` atomically (a temporary folder renamed when complete)."""
    from ssa_sim.atomic import atomic_dir

    sel = res.subset(SKY_SUBSET)
    metrics = res.metrics()
    metrics25 = res.metrics(sel)
    curves_all = res.curves()
    curves25 = res.curves(sel)
    n, n25 = len(res.names), int(sel.sum())
    with atomic_dir(out) as tmp:
        (tmp / "metrics.json").write_text(json.dumps(metrics, indent=1) + "\n")
        (tmp / "metrics_sky25.json").write_text(json.dumps(metrics25, indent=1) + "\n")
        if res.curve:
            summary = {"n_images": n, "n_images_sky25": n25, "all": curves_all, "sky25": curves25}
            (tmp / "curves.json").write_text(json.dumps(summary, indent=1) + "\n")
        lines = [
            "name,sky_fraction," + ",".join(f"{m}_{k}" for m in res.point for k in ("tp", "fp", "fn", "tn"))
        ]
        for i, name in enumerate(res.names):
            vals = [str(int(v)) for m in res.point for v in res.point[m][i]]
            lines.append(f"{name},{res.sky_fraction[i]:.4f}," + ",".join(vals))
        (tmp / "per_image.csv").write_text("\n".join(lines) + "\n")
        if n:
            plot_sky_hist(
                res.sky_fraction, tmp / "sky_hist.png", f"{title} sky proportion ({n} images)".strip()
            )
        if n and res.curve:
            plot_pr(curves_all, metrics, tmp / "pr_all.png", f"{title} all {n} images".strip())
            if n25:
                plot_pr(
                    curves25, metrics25, tmp / "pr_sky25.png", f"{title} {n25} images with > 25 % sky".strip()
                )
    return metrics


def format_table(metrics: dict) -> str:
    """Markdown table of the operating points."""

    def f(v):
        return "-" if v is None else f"{v:.3f}"

    rows = ["| method | precision | recall | IoU |", "|---|---|---|---|"]
    for m, s in metrics.items():
        rows.append(f"| {m} | {f(s['precision'])} | {f(s['recall'])} | {f(s['iou'])} |")
    return "\n".join(rows)
