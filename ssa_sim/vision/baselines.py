"""Classic sky segmenters the paper compares with (section 3.3, methods 1-4).

Each baseline is `f(rgb, param=None) -> (H, W) bool sky mask` for an (H, W, 3) uint8 RGB image, and has one
parameter to sweep for a precision-recall curve (`BASELINE_PARAM_RANGES`; `param=None` is the default
operating point, `BASELINE_DEFAULTS`). Colour conversions are those of `ssa_sim.vision.features` (H as a
fraction of the circle, grey = BT.601 luma y8), so the baselines see exactly what the trees see.

- hsv_hand: V > param * max(V) and 0.4 < H < 0.7 (param = 0.7 in the paper).
- otsu_blue / otsu_gray: Otsu's threshold t on the uint8 blue channel / grey image (cv2.THRESH_OTSU);
  sky = value > t + param, param an offset in grey levels (0 = plain Otsu).
- fisher_rgb: Thurrowgood et al. (2009) as the paper describes it — see `fisher_rgb`.
"""

from __future__ import annotations

from collections.abc import Callable

import cv2
import numpy as np

from ssa_sim.vision.features.compute import check_rgb, compute_features, grey8, hsv_float
from ssa_sim.vision.features.spec import feature_index

HSV_H_LO, HSV_H_HI = np.float32(0.4), np.float32(0.7)

# Fisher-RGB threshold search (our reading of the paper's one-sentence description of [23]).
FISHER_BINS = 64  # histogram bins between the image's min and max FD_RGB
FISHER_WINDOW = 0.15  # half-width, in sky proportion, of the window searched for a valley


def hsv_hand(rgb: np.ndarray, param: float | None = None) -> np.ndarray:
    """Hand-tuned HSV: bright (V > param * max V, param default 0.7) and blue-to-purple (0.4 < H < 0.7)."""
    frac = 0.7 if param is None else float(param)
    hue, _, val = hsv_float(rgb)
    return (val > np.float32(frac) * val.max()) & (hue > HSV_H_LO) & (hue < HSV_H_HI)


def _otsu(channel8: np.ndarray, offset: float | None) -> np.ndarray:
    t, _ = cv2.threshold(channel8, 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
    return channel8.astype(np.float32) > np.float32(t + (0.0 if offset is None else float(offset)))


def otsu_blue(rgb: np.ndarray, param: float | None = None) -> np.ndarray:
    """Otsu on the blue channel: sky = B8 > t_otsu + param (param in grey levels, default 0)."""
    return _otsu(np.ascontiguousarray(check_rgb(rgb)[:, :, 2]), param)


def otsu_gray(rgb: np.ndarray, param: float | None = None) -> np.ndarray:
    """Otsu on the grey image (BT.601 luma y8): sky = y8 > t_otsu + param."""
    return _otsu(grey8(rgb), param)


def fisher_threshold(fd: np.ndarray, sky_fraction: float) -> float:
    """The per-image FD_RGB threshold of our Thurrowgood-style search.

    Reading of the paper ("depends on the presumed proportions of sky and non-sky in the image and assumes
    that it is better to take a threshold value that itself does not occur too much in the image"):
    1. the presumed sky proportion p places a first threshold at the (1 - p) quantile of FD_RGB (a fraction
       p of the pixels above it);
    2. a histogram of FD_RGB (FISHER_BINS bins between min and max, smoothed by [1 2 1]/4) is searched,
       between the (1 - p - w) and (1 - p + w) quantiles (w = FISHER_WINDOW), for its lowest bin: a valley,
       i.e. a value that itself occurs little;
    3. the threshold is the middle of the run of lowest bins nearest the first threshold (so an empty gap
       between two modes is cut in its centre).
    """
    flat = fd.ravel()
    lo, hi = float(flat.min()), float(flat.max())
    if hi <= lo:
        return lo  # a flat image: nothing is above it
    q_lo = float(np.clip(1.0 - sky_fraction - FISHER_WINDOW, 0.0, 1.0))
    q_mid = float(np.clip(1.0 - sky_fraction, 0.0, 1.0))
    q_hi = float(np.clip(1.0 - sky_fraction + FISHER_WINDOW, 0.0, 1.0))
    t_lo, t_mid, t_hi = np.quantile(flat, [q_lo, q_mid, q_hi])
    hist, edges = np.histogram(flat, bins=FISHER_BINS, range=(lo, hi))
    smooth = np.convolve(np.pad(hist.astype(np.float64), 1, mode="edge"), [0.25, 0.5, 0.25], mode="valid")
    centres = 0.5 * (edges[:-1] + edges[1:])
    inside = np.flatnonzero((centres >= t_lo) & (centres <= t_hi))
    if inside.size == 0:
        return float(t_mid)
    low = smooth[inside].min()
    # Runs of consecutive lowest bins inside the window; take the run nearest the first guess and its
    # middle, so that an empty gap between two modes is cut in its centre rather than at a mode's edge.
    is_low = np.zeros(len(centres) + 2, bool)
    is_low[inside + 1] = smooth[inside] == low
    starts = np.flatnonzero(is_low[1:-1] & ~is_low[:-2])
    ends = np.flatnonzero(is_low[1:-1] & ~is_low[2:])
    mids = 0.5 * (centres[starts] + centres[ends])
    dist = np.where((centres[starts] <= t_mid) & (t_mid <= centres[ends]), 0.0, np.abs(mids - t_mid))
    return float(mids[np.argmin(dist)])


def fisher_rgb(rgb: np.ndarray, param: float | None = None) -> np.ndarray:
    """Fisher-RGB adaptive threshold: sky = FD_RGB > fisher_threshold(FD_RGB, p), p = param (default 0.5).

    FD_RGB = -3.77 R - 1.25 G + 12.40 B - 4.62 (feature 30, the paper's weights; sky is high).
    """
    p = 0.5 if param is None else float(param)
    fd = compute_features(rgb, [feature_index("fd_rgb")])[:, :, 0]
    return fd > np.float32(fisher_threshold(fd, p))


BASELINES: dict[str, Callable[..., np.ndarray]] = {
    "hsv_hand": hsv_hand,
    "otsu_blue": otsu_blue,
    "otsu_gray": otsu_gray,
    "fisher_rgb": fisher_rgb,
}

# Sweeps for precision-recall curves; from high recall (permissive) to high precision (strict).
BASELINE_PARAM_RANGES: dict[str, np.ndarray] = {
    "hsv_hand": np.round(np.linspace(0.0, 0.95, 20), 4),  # V fraction of max V
    "otsu_blue": np.arange(-100.0, 101.0, 10.0),  # offset added to Otsu's threshold, grey levels
    "otsu_gray": np.arange(-100.0, 101.0, 10.0),
    "fisher_rgb": np.round(np.linspace(0.95, 0.05, 19), 4),  # presumed sky proportion
}
BASELINE_DEFAULTS: dict[str, float] = {"hsv_hand": 0.7, "otsu_blue": 0.0, "otsu_gray": 0.0, "fisher_rgb": 0.5}
