"""How far can the 34 features go? Random-forest bounds on the same pixels the trees learn from.

    .venv/bin/python experiments/segmentation/upper_bound.py [--data-root ../shared/data/sky] [--pixels 80000]

A random forest (30 trees, min leaf 20, all 34 features) is far more flexible than a J48 tree with
M = 2000. It is scored over sky-probability thresholds 0.1..0.5 (the best threshold is an oracle choice,
so these are upper bounds, not shipped settings):
1. trained on each calibration fold of train_trees.yaml (CamVid 0016E5 / 0006R0 + even / odd ADE20K
   train), scored on the other fold (ADE20K: images with sky);
2. trained on all training data (CamVid 0006R0 + 0016E5 + ADE20K train), scored on the test splits;
3. in-domain: trained on half of the ADE20K val images (by image), scored on the other half, both ways.
Pixels are sampled uniformly over labelled pixels, ~25 % from ADE20K as in train-tree (no augmentation).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

THRESHOLDS = (0.1, 0.2, 0.3, 0.4, 0.5)


def load(root: Path, rel: str, keep=None, sky_only: bool = False) -> dict:
    from ssa_sim.vision.datasets import read_mask_folder, sequence_prefix
    from ssa_sim.vision.features.compute import compute_features
    from ssa_sim.vision.features.spec import ALL_FEATURES

    imgs = read_mask_folder(root / rel, size=120)
    if keep is not None:
        imgs = [s for k, s in enumerate(imgs) if keep(k, sequence_prefix(s.name))]
    if sky_only:
        imgs = [s for s in imgs if np.any(s.mask == 255)]
    F = np.stack([compute_features(s.rgb, ALL_FEATURES).reshape(-1, 34) for s in imgs])
    return {"F": F, "M": np.stack([s.mask.ravel() for s in imgs])}


def sample(sets: list[dict], n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    F = np.concatenate([s["F"].reshape(-1, 34) for s in sets])
    M = np.concatenate([s["M"].ravel() for s in sets])
    idx = np.sort(rng.choice(np.flatnonzero(M != 128), size=n, replace=False))
    return F[idx], (M[idx] == 255).astype(np.int64)


def sample_mix(cv: dict, ade: dict, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    na = int(round(n * (ade["M"] != 128).sum() / ((ade["M"] != 128).sum() + (cv["M"] != 128).sum())))
    Xc, yc = sample([cv], n - na, rng)
    Xa, ya = sample([ade], na, rng)
    return np.concatenate([Xc, Xa]), np.concatenate([yc, ya])


def ious(clf, data: dict) -> list[float]:
    p = clf.predict_proba(data["F"].reshape(-1, 34))[:, 1]
    M = data["M"].ravel()
    val, sky = M != 128, M == 255
    out = []
    for t in THRESHOLDS:
        P = p >= t
        tp, fp, fn = (P & sky & val).sum(), (P & ~sky & val).sum(), (~P & sky & val).sum()
        out.append(round(float(tp / max(tp + fp + fn, 1)), 3))
    return out


def main() -> int:
    from sklearn.ensemble import RandomForestClassifier

    ap = argparse.ArgumentParser()
    ap.add_argument("--data-root", default=str(ROOT / ".." / "shared" / "data" / "sky"))
    ap.add_argument("--pixels", type=int, default=80_000)
    args = ap.parse_args()
    root = Path(args.data_root)
    rng = np.random.default_rng(2009)

    def rf(X, y):
        return RandomForestClassifier(30, min_samples_leaf=20, n_jobs=1, random_state=0).fit(X, y)

    print(f"IoU at sky-probability thresholds {THRESHOLDS}")
    cv = {s: load(root, "camvid/train", lambda k, p, s=s: p == s) for s in ("0016E5", "0006R0")}
    ade = {o: load(root, "ade20k_sky/train", lambda k, p, o=o: k % 2 == o) for o in (0, 1)}
    ade_sky = {o: load(root, "ade20k_sky/train", lambda k, p, o=o: k % 2 == o, sky_only=True) for o in (0, 1)}
    for (a, b, oa, ob) in (("0016E5", "0006R0", 0, 1), ("0006R0", "0016E5", 1, 0)):
        clf = rf(*sample_mix(cv[a], ade[oa], args.pixels, rng))
        print(f"validation fold (learn {a} + ADE {oa}): CamVid {b} {ious(clf, cv[b])}  ADE {ob} (sky images) {ious(clf, ade_sky[ob])}")
    allcv = {"F": np.concatenate([cv["0016E5"]["F"], cv["0006R0"]["F"]]), "M": np.concatenate([cv["0016E5"]["M"], cv["0006R0"]["M"]])}
    allade = {"F": np.concatenate([ade[0]["F"], ade[1]["F"]]), "M": np.concatenate([ade[0]["M"], ade[1]["M"]])}
    clf = rf(*sample_mix(allcv, allade, args.pixels, rng))
    print(f"all training data -> ADE20K val {ious(clf, load(root, 'ade20k_sky/val'))}  CamVid test {ious(clf, load(root, 'camvid/test'))}")
    halves = {o: load(root, "ade20k_sky/val", lambda k, p, o=o: k % 2 == o) for o in (0, 1)}
    tot = np.zeros((len(THRESHOLDS), 3))
    for o in (0, 1):
        clf = rf(*sample([halves[o]], args.pixels // 2, rng))
        p = clf.predict_proba(halves[1 - o]["F"].reshape(-1, 34))[:, 1]
        M = halves[1 - o]["M"].ravel()
        for j, t in enumerate(THRESHOLDS):
            P = p >= t
            tot[j] += [(P & (M == 255)).sum(), (P & (M == 0)).sum(), (~P & (M == 255)).sum()]
    print(f"in-domain ADE20K val, 2-fold by image {[round(float(a / (a + b + c)), 3) for a, b, c in tot]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
