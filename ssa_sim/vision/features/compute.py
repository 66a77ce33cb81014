"""Features of whole images: `compute_features(rgb, ids)` -> an (H, W, len(ids)) float32 array.

Only the intermediates the requested ids need are computed, and they are shared between features (grey
image, HSV, YCbCr, patch sums). Feature numbers, names and recipes: spec.py.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.vision.features.frame import Frame
from ssa_sim.vision.features.spec import FEATURE_NAMES


def check_rgb(rgb: np.ndarray, source: str | None = None) -> np.ndarray:
    """Validate an (H, W, 3) uint8 RGB image (H, W >= 3); returns it C-contiguous."""
    if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        shape = getattr(rgb, "shape", None)
        dtype = getattr(rgb, "dtype", None)
        raise InputError(source, None, f"expected an HxWx3 uint8 RGB image, got shape {shape} dtype {dtype}")
    if rgb.shape[0] < 3 or rgb.shape[1] < 3:
        raise InputError(source, None, f"image {rgb.shape[1]}x{rgb.shape[0]} is too small (min 3x3)")
    return np.ascontiguousarray(rgb)


def _check_ids(ids: Sequence[int]) -> list[int]:
    out = []
    for i in ids:
        if int(i) != i or int(i) not in FEATURE_NAMES:
            raise KeyError(f"unknown feature id {i!r}; valid ids are 1..{max(FEATURE_NAMES)}")
        out.append(int(i))
    return out


def feature_planes(rgb: np.ndarray, ids: Sequence[int]) -> list[np.ndarray]:
    """The requested features as a list of contiguous (H, W) float32 planes (no stacking copy).

    Faster than `compute_features` for callers that index planes one feature at a time (tree inference).
    """
    frame = Frame(check_rgb(rgb))
    cache: dict[int, np.ndarray] = {}
    planes = []
    for fid in _check_ids(ids):
        if fid not in cache:
            cache[fid] = np.ascontiguousarray(frame.feature(fid), dtype=np.float32)
        planes.append(cache[fid])
    return planes


def compute_features(rgb: np.ndarray, ids: Sequence[int], out: np.ndarray | None = None) -> np.ndarray:
    """Features `ids` (paper numbers 1..34) of an (H, W, 3) uint8 RGB image -> (H, W, len(ids)) float32.

    out: an optional (H, W, len(ids)) float32 array to fill and return. Pass one when calling per frame:
    a fresh output of a few hundred kB costs more in page faults than the features themselves on some
    machines (mmap-sized allocations are returned to the OS on every free).
    """
    planes = feature_planes(rgb, ids)
    h, w = rgb.shape[:2]
    k = len(planes)
    if out is not None:
        if out.shape != (h, w, k) or out.dtype != np.float32:
            raise ValueError(f"out must be a ({h}, {w}, {k}) float32 array, got {out.shape} {out.dtype}")
        for j, p in enumerate(planes):
            out[:, :, j] = p
        return out
    if k == 0:
        return np.zeros((h, w, 0), np.float32)
    if k == 1:
        return planes[0][:, :, None]
    return cv2.merge(planes).reshape(h, w, k)


def grey8(rgb: np.ndarray) -> np.ndarray:
    """The grey image y8 (BT.601 luma, OpenCV's integer RGB->YCrCb Y), (H, W) uint8."""
    return Frame(check_rgb(rgb)).y8


def hsv_float(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(H, S, V) float32 planes of the exact recipe (H as a fraction of the circle)."""
    return Frame(check_rgb(rgb)).hsv
