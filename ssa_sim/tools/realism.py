"""`compare-sets`: how far apart two mask folders are in what the sky segmenters see.

The measure (docs/rendering.md, "Realism score"):
  1. every image is pre-processed as `eval-seg` does (LMimresizecrop to 120 x 120) and its 34 features
     (ssa_sim.vision.features) are computed; from each image up to `PIXELS_PER_CLASS` labelled pixels of
     each class (sky, non-sky) are drawn at random (a fixed stream per image name), so every image
     weighs about the same and big images do not dominate;
  2. for each class c and feature j, the 1-D Wasserstein-1 distance between the two sets' samples
     (the mean absolute difference of their quantile functions on `N_QUANTILES` levels), divided by the
     standard deviation of feature j over both sets and both classes pooled: "how many pooled standard
     deviations apart", comparable across features with different units;
  3. feature_distance = the mean over the 2 x 34 (class, feature) pairs.
Symmetric by construction (the pooled scale and |QA - QB| are), exactly 0 for a set against itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ssa_sim.rng import child_rng

PIXELS_PER_CLASS = 300
N_QUANTILES = 200
SIZE = 120  # eval-seg's default pre-processing
FEATURE_IDS = tuple(range(1, 35))
CLASSES = ("sky", "non_sky")


@dataclass(frozen=True)
class SetSample:
    """Per-class feature samples of one mask folder: sky (Ns, 34), non_sky (Nn, 34) float32."""

    folder: str
    n_images: int
    sky: np.ndarray
    non_sky: np.ndarray

    def by_class(self, c: str) -> np.ndarray:
        return self.sky if c == "sky" else self.non_sky


def sample_folder(folder: str | Path, progress: bool = False) -> SetSample:
    """Feature samples of a mask folder (see the module docstring); DatasetError for a bad folder."""
    from tqdm import tqdm

    from ssa_sim.vision.datasets import list_mask_folder, read_pair
    from ssa_sim.vision.features.compute import compute_features

    items = list_mask_folder(folder)
    sky, non = [], []
    buf = None
    for name, ip, mp in tqdm(items, desc=f"features {Path(folder).name}", unit="img", disable=not progress):
        s = read_pair(name, ip, mp, SIZE)
        if buf is None or buf.shape[:2] != s.rgb.shape[:2]:
            buf = np.empty(s.rgb.shape[:2] + (len(FEATURE_IDS),), np.float32)
        f = compute_features(s.rgb, FEATURE_IDS, out=buf).reshape(-1, len(FEATURE_IDS))
        m = s.mask.reshape(-1)
        rng = child_rng(0, f"realism.{name}")
        for value, acc in ((255, sky), (0, non)):
            idx = np.flatnonzero(m == value)
            if idx.size > PIXELS_PER_CLASS:
                idx = np.sort(rng.choice(idx, PIXELS_PER_CLASS, replace=False))
            acc.append(f[idx].copy())
    empty = np.empty((0, len(FEATURE_IDS)), np.float32)
    return SetSample(
        str(folder), len(items), np.concatenate(sky) if sky else empty, np.concatenate(non) if non else empty
    )


def _quantiles(x: np.ndarray) -> np.ndarray:
    levels = (np.arange(N_QUANTILES) + 0.5) / N_QUANTILES
    return np.quantile(x.astype(np.float64), levels, axis=0)


def _moments(s: SetSample) -> tuple[int, np.ndarray, np.ndarray]:
    x = np.concatenate([s.sky, s.non_sky]).astype(np.float64)
    return len(x), x.mean(axis=0), x.var(axis=0)


def _pooled_var(ma, mb) -> np.ndarray:
    # from each set's moments with commutative operations only, so d(a, b) == d(b, a) bit for bit
    (na, mua, va), (nb, mub, vb) = ma, mb
    mu = (na * mua + nb * mub) / (na + nb)
    return (na * (va + (mua - mu) ** 2) + nb * (vb + (mub - mu) ** 2)) / (na + nb)


def distance_table(a: SetSample, b: SetSample) -> dict[str, np.ndarray]:
    """Per class, the (34,) scaled Wasserstein-1 distances between sets a and b."""
    scale = np.sqrt(_pooled_var(_moments(a), _moments(b)))
    scale[scale <= 0] = 1.0  # a constant feature: any difference is then in its own units
    out = {}
    for c in CLASSES:
        xa, xb = a.by_class(c), b.by_class(c)
        if len(xa) == 0 or len(xb) == 0:
            raise ValueError(f"class {c} is absent from {a.folder if len(xa) == 0 else b.folder}")
        out[c] = np.abs(_quantiles(xa) - _quantiles(xb)).mean(axis=0) / scale
    return out


def feature_distance(a: SetSample, b: SetSample) -> float:
    t = distance_table(a, b)
    return float(np.mean([t[c] for c in CLASSES]))
