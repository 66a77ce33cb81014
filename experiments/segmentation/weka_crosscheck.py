"""Cross-check of J48Tree against WEKA 3.6 J48 (-C 0.05 -M 500) on 50,000 training pixels.

Needs `apt-get install weka` (/usr/share/java/weka.jar). Run from the project root:
    .venv/bin/python experiments/segmentation/weka_crosscheck.py
"""
import numpy as np, subprocess, copy, re
from pathlib import Path
from ssa_sim.vision.train import load_config, load_sources, sample_training_pixels
from ssa_sim.vision.tree import J48Tree, write_arff
from ssa_sim.vision.features import FEATURE_NAMES, BF_FEATURES
import sys
sys.path.insert(0, ".")
cfg = load_config('experiments/segmentation/train_trees.yaml')
cfg = cfg.model_copy(update={"n_pixels": 50000})
data = load_sources(cfg, Path('../shared/data/sky'), 'x')
X, y, _ = sample_training_pixels(cfg, data)
for tag, ids, M in (("bf", list(BF_FEATURES), 500), ("hsv", [4, 5, 6], 500), ("all", list(range(1, 35)), 500)):
    cols = [i-1 for i in ids]
    names = [FEATURE_NAMES[i] for i in ids]
    write_arff(f"/tmp/{tag}.arff", X[:, cols], y, names)
    out = subprocess.run(["java", "-Xmx1g", "-cp", "/usr/share/java/weka.jar", "weka.classifiers.trees.J48", "-C", "0.05", "-M", str(M), "-t", f"/tmp/{tag}.arff", "-no-cv", "-d", f"/tmp/{tag}.model"], capture_output=True, text=True).stdout
    ours = J48Tree(min_leaf=M, feature_ids=ids).fit(X[:, cols], y)
    acc = (ours.predict(X[:, cols]) == y).mean()
    print("=== WEKA", tag); print(out[:out.find("=== Error on training data")][:3000])
    m = re.search(r"Correctly Classified Instances\s+(\d+)\s+([\d.]+)", out); print("weka train acc", m.group(2) if m else None)
    print("=== ours", tag, "leaves", ours.n_leaves_, "train acc", round(acc*100, 4)); print(ours.describe())
