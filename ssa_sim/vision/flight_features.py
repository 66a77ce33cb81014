"""Features 35-59: frame-adaptive and larger-context features for the flying camera (issue #11).

The paper's 34 features (features.py) describe a pixel and its 5x5 patch; a grey, hazy or dim sky seen
from a UAV looks like ground to them. These add what Otsu's method has (the frame's own statistics) and
wider context, each from exact integers finished by one double operation and a float32 rounding, so the
C export (cfeatures.py) reproduces them bit for bit.

Notation: c8 is one of three uint8 channels, b8 (blue), y8 (BT.601 luma, features.py) or cb8 (Cb);
d8 = max(r8, g8, b8) - min(r8, g8, b8) (chroma). "f32(K / D)" is the double division of the exact
integer K by the double D, rounded to float32. N = H * W.

Frame statistics (integers):
  otsu(c8): t maximising (S n1 - N s1)^2 / (n1 (N - n1)) over t = 0..255 with 0 < n1 < N, where n1 / s1
            are the count / sum of the pixels <= t and S the sum of all (numerator an exact int64 turned
            into a double, then d * d / ((double) n1 * (double) n2) in double); the first maximum wins;
            a one-valued image gives t = that value. Sky is c8 > t, as cv2.THRESH_OTSU's binary output.
  top(c8):  the lower median sorted[(n - 1) // 2] of c8 over the top R = max(1, H // 10) rows.
  pQ:       sorted(y8)[(Q (N - 1)) // 100] over the frame, Q = 10, 50, 90.
Window sums Sk(c8) over k x k windows (k = 9, 17, 33), border REPLICATE (the edge pixel repeated:
  unlike reflect-101 it needs no minimum image size), exact int32.

Features:
  35-37 b/y/cb_otsu     f32((c8 - otsu(c8)) / 255.0)
  38-40 b/y/cb_top      f32((c8 - top(c8)) / 255.0)
  41-43 y_p10/p50/p90   f32(pQ / 255.0)                       (one value per frame)
  44    y_p90_rel       f32((y8 - p90) / 255.0)
  45-47 y_mean9/17/33   f32(Sk(y8) / (k^2 * 255.0))
  48-50 cb_mean9/17/33  f32(Sk(cb8) / (k^2 * 255.0))
  51-53 b_mean9/17/33   f32(Sk(b8) / (k^2 * 255.0))
  54    b_otsu_mean9    f32((S9(b8) - 81 otsu(b8)) / (81 * 255.0))   (Otsu's decision, smoothed)
  55    cb_otsu_mean9   f32((S9(cb8) - 81 otsu(cb8)) / (81 * 255.0))
  56    y_std9          f32(sqrt((81 S9(y8^2) - S9(y8)^2) / (81^2 * 255^2)))  (numerator exact int64)
  57    chroma          f32(d8 / 255.0)
  58    chroma_mean9    f32(S9(d8) / (81 * 255.0))
  59    y_local33       f32((1089 y8 - S33(y8)) / (1089 * 255.0))   (pixel against its 33 x 33 surround)
  60-62 b/y/cb_otsu_above  f32(A / (double) H), A = the number of pixels above (same column, rows 0 .. row - 1)
                        with c8 <= otsu(c8), i.e. not sky by Otsu: sky is what has no ground above it
  63-65 b/y/cb_otsu_eta    f32(best / (double)(N Q - S^2)), best the maximal Otsu score and Q the sum of c8^2:
                        Otsu's separability (between-class over total variance, one value per frame; 0 if flat)
  66-68 b/y/cb_otsu_horizon f32((C9(x) - 9 row) / (9.0 H)), C9(x) the sum over columns x-4 .. x+4 (replicate)
                        of each column's count of c8 > otsu(c8): positive above the horizon that Otsu's sky
                        pixels, stacked from the top, would draw in the 9 columns around the pixel
"""

from __future__ import annotations

import cv2
import numpy as np

FLIGHT_NAMES: dict[int, str] = {
    35: "b_otsu",
    36: "y_otsu",
    37: "cb_otsu",
    38: "b_top",
    39: "y_top",
    40: "cb_top",
    41: "y_p10",
    42: "y_p50",
    43: "y_p90",
    44: "y_p90_rel",
    45: "y_mean9",
    46: "y_mean17",
    47: "y_mean33",
    48: "cb_mean9",
    49: "cb_mean17",
    50: "cb_mean33",
    51: "b_mean9",
    52: "b_mean17",
    53: "b_mean33",
    54: "b_otsu_mean9",
    55: "cb_otsu_mean9",
    56: "y_std9",
    57: "chroma",
    58: "chroma_mean9",
    59: "y_local33",
    60: "b_otsu_above",
    61: "y_otsu_above",
    62: "cb_otsu_above",
    63: "b_otsu_eta",
    64: "y_otsu_eta",
    65: "cb_otsu_eta",
    66: "b_otsu_horizon",
    67: "y_otsu_horizon",
    68: "cb_otsu_horizon",
}
FLIGHT_IDS: tuple[int, ...] = tuple(sorted(FLIGHT_NAMES))
# Channel and window of each feature (the C export reads the same table).
OTSU_REL = {35: "b", 36: "y", 37: "cb"}
TOP_REL = {38: "b", 39: "y", 40: "cb"}
PERCENTILE = {41: 10, 42: 50, 43: 90}
MEANS = {
    45: ("y", 9),
    46: ("y", 17),
    47: ("y", 33),
    48: ("cb", 9),
    49: ("cb", 17),
    50: ("cb", 33),
    51: ("b", 9),
    52: ("b", 17),
    53: ("b", 33),
    58: ("d", 9),
}
OTSU_MEANS = {54: ("b", 9), 55: ("cb", 9)}
OTSU_ABOVE = {60: "b", 61: "y", 62: "cb"}
OTSU_ETA = {63: "b", 64: "y", 65: "cb"}
OTSU_HORIZON = {66: "b", 67: "y", 68: "cb"}
HORIZON_COLS = 9
# Features that need the RGB channels (blue, chroma): not in the DSP's YCbCr subset.
RGB_BASED = (35, 38, 51, 52, 53, 54, 57, 58, 60, 63, 66)
TOP_FRACTION_DEN = 10  # top rows: max(1, H // 10)


def otsu_threshold(hist: np.ndarray) -> int:
    """The recipe's Otsu threshold from a 256-bin integer histogram (module docstring)."""
    return otsu(hist)[0]


def otsu(hist: np.ndarray) -> tuple[int, float]:
    """(threshold, separability eta) of the recipe from a 256-bin integer histogram."""
    h = np.asarray(hist, np.int64)
    n1 = np.cumsum(h)
    s1 = np.cumsum(h * np.arange(256, dtype=np.int64))
    n, s = int(n1[-1]), int(s1[-1])
    n2 = n - n1
    ok = (n1 > 0) & (n2 > 0)
    if not ok.any():
        return int(np.argmax(h > 0)), 0.0
    d = (s * n1 - n * s1).astype(np.float64)
    den = n1.astype(np.float64) * n2.astype(np.float64)
    score = np.where(ok, d * d / np.where(ok, den, 1.0), -1.0)
    t = int(np.argmax(score))
    q = int(np.sum(h * np.arange(256, dtype=np.int64) ** 2))
    return t, float(score[t] / float(n * q - s * s))


def lower_order_statistic(hist: np.ndarray, k: int) -> int:
    """sorted(values)[k] from a 256-bin histogram."""
    return int(np.searchsorted(np.cumsum(np.asarray(hist, np.int64)), k, side="right"))


def hist8(img8: np.ndarray) -> np.ndarray:
    """256-bin histogram (int64) of a uint8 image (cv2.calcHist counts exactly in float32 below 2^24 pixels)."""
    img8 = np.ascontiguousarray(img8)
    if img8.size < (1 << 24):
        return cv2.calcHist([img8.reshape(-1, 1)], [0], None, [256], [0, 256]).ravel().astype(np.int64)
    return np.bincount(img8.ravel(), minlength=256).astype(np.int64)


def box_sum(img: np.ndarray, k: int) -> np.ndarray:
    """Exact k x k window sums (replicate border) of a uint8 or int32 image, int32 (H, W)."""
    return cv2.boxFilter(img, cv2.CV_32S, (k, k), normalize=False, borderType=cv2.BORDER_REPLICATE)


def _f32_div(k: np.ndarray, den: float) -> np.ndarray:
    return (np.asarray(k, np.float64) / float(den)).astype(np.float32)


class FlightFrame:
    """Lazily computed intermediates of the flight features for one features._Frame."""

    def __init__(self, frame):
        self.f = frame
        self._cache: dict = {}

    def chan8(self, c: str) -> np.ndarray:
        f = self.f
        if c == "b":
            return f.rgb8[2]
        if c == "y":
            return f.y8
        if c == "cb":
            return f.ycc8[1]
        if c == "d":
            key = ("d8",)
            if key not in self._cache:
                r8, g8, b8 = f.rgb8
                self._cache[key] = cv2.subtract(cv2.max(cv2.max(r8, g8), b8), cv2.min(cv2.min(r8, g8), b8))
            return self._cache[key]
        raise KeyError(c)

    def _memo(self, key, fn):
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    def otsu(self, c: str) -> int:
        return self.otsu_eta(c)[0]

    def hist(self, c: str) -> np.ndarray:
        return self._memo(("hist", c), lambda: hist8(self.chan8(c)))

    def otsu_eta(self, c: str) -> tuple[int, float]:
        return self._memo(("otsu", c), lambda: otsu(self.hist(c)))

    def top(self, c: str) -> int:
        def med():
            rows = max(1, self.f.h // TOP_FRACTION_DEN)
            part = np.ascontiguousarray(self.chan8(c)[:rows])
            return lower_order_statistic(hist8(part), (part.size - 1) // 2)

        return self._memo(("top", c), med)

    def percentile(self, q: int) -> int:
        def pct():
            return lower_order_statistic(self.hist("y"), (q * (self.f.y8.size - 1)) // 100)

        return self._memo(("pct", q), pct)

    def sum(self, c: str, k: int) -> np.ndarray:
        return self._memo(("sum", c, k), lambda: box_sum(self.chan8(c), k))

    def _rel(self, c: str, ref: int) -> np.ndarray:
        table = ((np.arange(256, dtype=np.float64) - ref) / 255.0).astype(np.float32)
        return cv2.LUT(self.chan8(c), table) if c != "d" else table[self.chan8(c)]

    def feature(self, fid: int) -> np.ndarray:
        f = self.f
        if fid in OTSU_REL:
            return self._rel(OTSU_REL[fid], self.otsu(OTSU_REL[fid]))
        if fid in TOP_REL:
            return self._rel(TOP_REL[fid], self.top(TOP_REL[fid]))
        if fid in PERCENTILE:
            return np.full((f.h, f.w), np.float32(self.percentile(PERCENTILE[fid]) / 255.0), np.float32)
        if fid == 44:
            return self._rel("y", self.percentile(90))
        if fid in MEANS:
            c, k = MEANS[fid]
            return _f32_div(self.sum(c, k), k * k * 255.0)
        if fid in OTSU_MEANS:
            c, k = OTSU_MEANS[fid]
            return _f32_div(self.sum(c, k).astype(np.int64) - k * k * self.otsu(c), k * k * 255.0)
        if fid == 56:
            y = f.y8
            s1 = self.sum("y", 9).astype(np.int64)
            sq = y.astype(np.int32)
            sq *= sq
            s2 = box_sum(sq, 9).astype(np.int64)
            num = 81 * s2 - s1 * s1
            return np.sqrt(num.astype(np.float64) / (81.0 * 81.0 * 255.0 * 255.0)).astype(np.float32)
        if fid == 57:
            return cv2.LUT(self.chan8("d"), (np.arange(256, dtype=np.float64) / 255.0).astype(np.float32))
        if fid == 59:
            num = 1089 * f.y8.astype(np.int32) - self.sum("y", 33)
            return _f32_div(num, 1089 * 255.0)
        if fid in OTSU_ABOVE:
            c = OTSU_ABOVE[fid]
            ground = cv2.compare(self.chan8(c), self.otsu(c), cv2.CMP_LE) & 1  # 1 where c8 <= t
            above = np.zeros((f.h, f.w), np.int32)
            np.cumsum(ground[:-1], axis=0, dtype=np.int32, out=above[1:])
            table = _f32_div(np.arange(f.h + 1), float(f.h))  # count -> f32(count / H), the same division
            return table[above]
        if fid in OTSU_ETA:
            return np.full((f.h, f.w), np.float32(self.otsu_eta(OTSU_ETA[fid])[1]), np.float32)
        if fid in OTSU_HORIZON:
            c = OTSU_HORIZON[fid]
            counts = np.count_nonzero(self.chan8(c) > self.otsu(c), axis=0).astype(np.int64)
            r = HORIZON_COLS // 2
            padded = np.concatenate([np.repeat(counts[:1], r), counts, np.repeat(counts[-1:], r)])
            csum = np.convolve(padded, np.ones(HORIZON_COLS, np.int64), mode="valid")
            n = HORIZON_COLS * f.h
            table = _f32_div(np.arange(-n, n + 1), float(n))  # key -> f32(key / (9 H)) for every key
            key = csum[None, :] + (n - HORIZON_COLS * np.arange(f.h, dtype=np.int64)[:, None])
            return table[key]
        raise KeyError(f"unknown flight feature {fid}")
