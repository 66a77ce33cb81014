"""Gain ratio (C4.5's own criterion) vs our information-gain growing, on the calibration folds.

    .venv/bin/python experiments/segmentation/gain_ratio_weka.py     # needs `apt-get install weka`

For each calibration fold of train_trees.yaml, the very pixels train-tree learns from are given to WEKA
3.6's J48 (`-C 0.05 -M 2000`: gain ratio with the MDL correction, the same pruning), WEKA's pruned tree is
parsed into our JSON model format (leaf counts from WEKA's "(n/errors)"), and both trees are scored on
the fold's validation sources over the m grid, exactly as the calibration scores ours. Prints, per
feature set, the mean validation IoU at m = 0 and at the best m for WEKA's tree and for J48Tree.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from ssa_sim.vision.features.spec import FEATURE_NAMES  # noqa: E402
from ssa_sim.vision.training.config import feature_set, load_config  # noqa: E402
from ssa_sim.vision.training.train import _fit, _prepare, load_sources, source_ious  # noqa: E402
from ssa_sim.vision.trees.arff import write_arff  # noqa: E402
from ssa_sim.vision.trees.model_file import tree_from_dict  # noqa: E402

WEKA_JAR = "/usr/share/java/weka.jar"
LINE = re.compile(r"^((?:\|   )*)(\S+) (<=|>) (\S+?)(?:: (\S+) \(([\d.]+)(?:/([\d.]+))?\))?$")


def parse_weka(text: str, names: list[str], ids: list[int]) -> list[dict]:
    """WEKA J48 text tree -> our JSON node list (preorder, 'feature' = paper feature id)."""
    body = text[text.index("------------------") + 19 : text.index("Number of Leaves")].strip().splitlines()
    rows = [LINE.match(s.rstrip()) for s in body if s.strip()]
    if any(r is None for r in rows):
        raise ValueError("unparsed WEKA line")
    nodes: list[dict] = []

    def build(i: int, depth: int) -> tuple[int, int]:
        """Build the subtree whose first test line is rows[i]; return (node index, next row)."""
        r = rows[i]
        k = len(nodes)
        nodes.append({"feature": ids[names.index(r.group(2))], "threshold": float(np.float32(r.group(4)))})
        kids = []
        for side in ("<=", ">"):
            r = rows[i]
            assert len(r.group(1)) // 4 == depth and r.group(3) == side
            if r.group(5) is not None:  # leaf on this line
                n, e = float(r.group(6)), float(r.group(7) or 0.0)
                cnt = [round(n - e), round(e)] if r.group(5) == "not_sky" else [round(e), round(n - e)]
                kids.append(len(nodes))
                nodes.append({"counts": cnt})
                i += 1
            else:
                c, i = build(i + 1, depth + 1)
                kids.append(c)
        nodes[k]["left"], nodes[k]["right"] = kids
        return k, i

    build(0, 0)

    def fill(k: int) -> list[int]:
        nd = nodes[k]
        if "counts" not in nd:
            a, b = fill(nd["left"]), fill(nd["right"])
            nd["counts"] = [a[0] + b[0], a[1] + b[1]]
        return nd["counts"]

    fill(0)
    return nodes


def val_ious(tree, val: dict, grid: list[float]) -> np.ndarray:
    """(n sources, len(grid)): per validation source, the IoU at each m."""
    return np.array(list(source_ious(tree, val, grid).values()))


def main() -> int:
    cfg_path = ROOT / "experiments" / "segmentation" / "train_trees.yaml"
    cfg = load_config(cfg_path)
    droot = ROOT / cfg.data_root
    cal = cfg.calibration
    grid = cal.m_grid
    folds = [(cal.train_sources, cal.val_sources)] + [(f.train_sources, f.val_sources) for f in cal.extra_folds]
    tmp = Path(tempfile.mkdtemp(prefix="weka_gr_"))
    res: dict[str, dict[str, list]] = {}
    for k, (tr, va) in enumerate(folds):
        X, y, _, _ = _prepare(cfg, droot, cfg_path, tr, "train")
        n_hold = int(round(cfg.holdout_fraction * len(y)))
        ours = _fit(cfg, X, y, False, "fit")
        val = load_sources(cfg, droot, cfg_path, va, "val")
        for name, spec in cfg.trees.items():
            if name not in ("full_tree", "bf_tree"):
                continue
            ids = feature_set(spec)
            names = [FEATURE_NAMES[i] for i in ids]
            arff = tmp / f"{name}_{k}.arff"
            write_arff(arff, X[n_hold:, [i - 1 for i in ids]], y[n_hold:], names)
            out = subprocess.run(["java", "-Xmx3g", "-cp", WEKA_JAR, "weka.classifiers.trees.J48", "-C", "0.05", "-M", str(cfg.min_leaf),
                                  "-t", str(arff), "-no-cv"], capture_output=True, text=True, check=True).stdout
            model = ours[name][0].to_dict(name=name, feature_names=names)
            model["nodes"] = parse_weka(out, names, ids)
            weka = tree_from_dict(model, f"weka {name}")
            print(f"fold {k} {name}: WEKA tree\n{weka.describe()}\nours\n{ours[name][0].describe()}", flush=True)
            for tag, t in (("weka_gain_ratio", weka), ("ours_info_gain", ours[name][0])):
                res.setdefault(f"{name} {tag}", []).extend(val_ious(t, val, grid))
    for key, rows in res.items():
        mean = np.mean(rows, axis=0)
        b = int(np.argmax(mean))
        print(f"{key}: validation mean IoU m=0 {mean[grid.index(0.0)]:.3f}, best {mean[b]:.3f} at m={grid[b]:+.1f} "
              f"(per source at best: {' / '.join(f'{r[b]:.3f}' for r in rows)})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
