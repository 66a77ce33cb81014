"""Cross-check of J48Tree against WEKA 3.6 J48 (-C 0.05 -M 500) on 50,000 training pixels.

Needs `apt-get install weka` (/usr/share/java/weka.jar). Run from the project root:
    .venv/bin/python experiments/segmentation/weka_crosscheck.py
Prints WEKA's pruned tree and ours (same samples, same features) for the BF, HSV and all-34 feature sets.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from ssa_sim.vision.features.spec import BF_FEATURES, FEATURE_NAMES  # noqa: E402
from ssa_sim.vision.training.config import load_config  # noqa: E402
from ssa_sim.vision.training.train import load_sources, sample_training_pixels  # noqa: E402
from ssa_sim.vision.trees.arff import write_arff  # noqa: E402
from ssa_sim.vision.trees.j48 import J48Tree  # noqa: E402

WEKA_JAR = "/usr/share/java/weka.jar"


def main() -> int:
    cfg = load_config(ROOT / "experiments" / "segmentation" / "train_trees.yaml")
    cfg = cfg.model_copy(update={"n_pixels": 50_000})
    data = load_sources(cfg, ROOT / cfg.data_root, "train_trees.yaml")
    X, y, _ = sample_training_pixels(cfg, data)
    tmp = Path(tempfile.mkdtemp(prefix="weka_"))
    for tag, ids in (("bf", list(BF_FEATURES)), ("hsv", [4, 5, 6]), ("all", list(range(1, 35)))):
        cols = [i - 1 for i in ids]
        arff = tmp / f"{tag}.arff"
        write_arff(arff, X[:, cols], y, [FEATURE_NAMES[i] for i in ids])
        cmd = ["java", "-Xmx1g", "-cp", WEKA_JAR, "weka.classifiers.trees.J48", "-C", "0.05", "-M", "500", "-t", str(arff), "-no-cv"]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        ours = J48Tree(min_leaf=500, feature_ids=ids).fit(X[:, cols], y)
        acc = float((ours.predict(X[:, cols]) == y).mean())
        print(f"=== WEKA {tag}")
        print(out[: out.find("=== Error on training data")])
        m = re.search(r"Correctly Classified Instances\s+(\d+)\s+([\d.]+)", out)
        print("WEKA training accuracy %", m.group(2) if m else None)
        print(f"=== ours {tag}: {ours.n_leaves_} leaves, training accuracy % {100 * acc:.4f} (leaf counts: not sky/sky)")
        print(ours.describe())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
