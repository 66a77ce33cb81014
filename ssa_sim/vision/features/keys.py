"""Integer keys: the tree's test `feature <= t` as `key <= bound`, shared by the numpy and C backends.

Many features are a non-decreasing function f of an exact integer key (a window sum, a uint8 value, ...).
Comparing the key with the largest key whose f is <= t, found once, is the decision of the float32
test bit for bit, without computing the float plane (nor a division or sqrt per pixel).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ssa_sim.vision.features.spec import TAB

# Paper features that are f(k) of an integer key k: feature -> (largest k, f replicating the numpy
# arithmetic). The C generator names each key's C expression (cgen/plan.py C_KEYS); 14 and 16 are window
# features that both backends compute only where the walk needs them.
INT_KEYS = {
    10: (25 * 255, lambda k: np.float32(k / 6375.0)),
    11: (25 * 25 * 255 * 255, lambda k: np.float32(math.sqrt(k / 40640625.0))),
    12: (25 * 25 * 255 * 255, lambda k: np.float32(1.0 - 1.0 / (1.0 + k / 40640625.0))),
    14: (625, lambda k: np.float32(k / 625.0)),
    16: (24 * 255, lambda k: np.float32(k / 6120.0)),
    # TAB[k] of a uint8 (TAB is increasing): the uint8 itself is the key, no float plane
    **{i: (255, lambda k: TAB[k]) for i in (1, 2, 3, 7, 8, 9, 18, 19)},
}


def int_bound(fid: int, threshold: float) -> int:
    """Largest integer key k with f(k) <= threshold (f of INT_KEYS, float32 threshold); -1 if none."""
    kmax, f = INT_KEYS[fid]
    t = np.float32(threshold)
    if f(0) > t:
        return -1
    lo, hi = 0, kmax  # invariant: f(lo) <= t
    if f(hi) <= t:
        return hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if f(mid) <= t:
            lo = mid
        else:
            hi = mid
    return lo


def largest_le(f, lo: int, hi: int, t) -> int:
    """Largest k in lo..hi with f(k) <= t, lo - 1 if none (f non-decreasing)."""
    if not f(lo) <= t:
        return lo - 1
    while lo < hi:
        k = lo + (hi - lo + 1) // 2
        if f(k) <= t:
            lo = k
        else:
            hi = k - 1
    return lo


def key_le(key: np.ndarray, bound: int, kmin: int, kmax: int):
    """key <= bound over a plane whose values lie in kmin..kmax: a bool if the bound decides all of them."""
    if bound < kmin:
        return False
    if bound >= kmax:
        return True
    return cv2.compare(key, bound, cv2.CMP_LE)
