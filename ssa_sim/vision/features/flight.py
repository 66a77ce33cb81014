"""The numpy flight features 35-70 (recipes in spec.py): Otsu statistics, order statistics, window sums.

`FlightFrame(frame)` computes them for one Frame (its `flight` attribute), each intermediate at most once.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ssa_sim.vision.features.spec import (
    HORIZON_COLS,
    MEANS,
    OTSU_ABOVE,
    OTSU_ETA,
    OTSU_HORIZON,
    OTSU_MEANS,
    OTSU_REL,
    OTSU_STRAIGHT,
    PERCENTILE,
    TOP_FRACTION_DEN,
    TOP_REL,
)


def otsu_threshold(hist: np.ndarray) -> int:
    """The recipe's Otsu threshold from a 256-bin integer histogram (module docstring)."""
    return otsu(hist)[0]


_V = np.arange(256, dtype=np.int64)
_V2 = _V * _V


def otsu(hist: np.ndarray) -> tuple[int, float]:
    """(threshold, separability eta) of the recipe from a 256-bin integer histogram.

    Only t from the first to before the last non-empty bin has 0 < n1 < N; the score is computed there
    alone (the same elementwise double arithmetic, few small-array calls)."""
    h = np.asarray(hist, np.int64)
    nz = np.flatnonzero(h)
    if nz.size < 2:  # one value (or none): t is it, eta 0
        return (int(nz[0]) if nz.size else 0), 0.0
    lo, hi = int(nz[0]), int(nz[-1])
    n1 = np.cumsum(h[lo:hi])
    hv = h * _V
    s1 = np.cumsum(hv[lo:hi])
    s1 += int(hv[:lo].sum())  # 0: bins below lo are empty
    n, s = int(h.sum()), int(hv.sum())
    d = (s * n1 - n * s1).astype(np.float64)
    d *= d
    d /= n1.astype(np.float64) * (n - n1).astype(np.float64)
    j = int(np.argmax(d))
    q = int(np.dot(h, _V2))
    return lo + j, float(d[j] / float(n * q - s * s))


def otsu_many(hists: np.ndarray) -> list[tuple[int, float]]:
    """otsu() of each row of a (k, 256) integer histogram array, bit for bit, in one set of array calls."""
    h = np.asarray(hists, np.int64)
    n1 = np.cumsum(h, axis=1)
    s1 = np.cumsum(h * _V, axis=1)
    n, s = n1[:, -1:], s1[:, -1:]
    d = (s * n1 - n * s1).astype(np.float64)
    d *= d
    n1f = n1.astype(np.float64)
    den = n1f * (n1f[:, -1:] - n1f)  # n1 n2 (exact): >= 1 where 0 < n1 < N, else 0 (and d = 0 there)
    d /= np.maximum(den, 1.0)  # the score where 0 < n1 < N (> 0: the classes' means differ), else 0
    score = d
    ts = np.argmax(score, axis=1)
    qs = h @ _V2
    out = []
    for j, t in enumerate(ts.tolist()):
        if not score[j, t] > 0:  # one value: the reference's special case
            out.append(otsu(h[j]))
            continue
        nn, ss = int(n[j, 0]), int(s[j, 0])
        out.append((t, float(score[j, t] / float(nn * int(qs[j]) - ss * ss))))
    return out


def straight_line_rms(counts: np.ndarray, h: int) -> np.float32:
    """Features 69-70 from the per-column counts (module docstring): exact integer sums, then doubles."""
    c = [int(v) for v in counts]
    n = len(c)
    sx, sxx = n * (n - 1) // 2, (n - 1) * n * (2 * n - 1) // 6
    sc, sxc, scc = sum(c), sum(x * v for x, v in enumerate(c)), sum(v * v for v in c)
    d, p, q = n * sxx - sx * sx, n * sxc - sx * sc, n * scc - sc * sc
    r2 = 0.0 if d == 0 else (float(q) - float(p) * float(p) / float(d)) / (float(n) * float(n))
    return np.float32(math.sqrt(max(r2, 0.0)) / float(h))


def lower_order_statistic(hist: np.ndarray, k: int) -> int:
    """sorted(values)[k] from a 256-bin histogram."""
    return int(np.searchsorted(np.cumsum(np.asarray(hist, np.int64)), k, side="right"))


def hist8(img8: np.ndarray) -> np.ndarray:
    """256-bin histogram (int64) of a uint8 image (cv2.calcHist counts exactly in float32 below 2^24 pixels)."""
    img8 = np.ascontiguousarray(img8)
    if img8.size < (1 << 24):
        flat = img8 if img8.ndim == 2 else img8.reshape(-1, 1)  # 2-D: one call, rows not pixels
        return cv2.calcHist([flat], [0], None, [256], [0, 256]).ravel().astype(np.int64)
    return np.bincount(img8.ravel(), minlength=256).astype(np.int64)


def box_sum(img: np.ndarray, k: int) -> np.ndarray:
    """Exact k x k window sums (replicate border) of a uint8 or int32 image, int32 (H, W)."""
    return cv2.boxFilter(img, cv2.CV_32S, (k, k), normalize=False, borderType=cv2.BORDER_REPLICATE)


def _f32_div(k: np.ndarray, den: float) -> np.ndarray:
    return (np.asarray(k, np.float64) / float(den)).astype(np.float32)


class FlightFrame:
    """Lazily computed intermediates of the flight features for one Frame (frame.py)."""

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

    # Channels whose Otsu statistics are computed together (otsu_many) when the first is asked for: the
    # numpy walk sets the channels its tree uses (fewer small-array calls than one channel at a time).
    otsu_group: tuple[str, ...] = ()

    def otsu_eta(self, c: str) -> tuple[int, float]:
        key = ("otsu", c)
        if key not in self._cache:
            group = self.otsu_group if c in self.otsu_group else (c,)
            if len(group) == 1:
                self._cache[key] = otsu(self.hist(c))
            else:
                for g, r in zip(group, otsu_many(np.stack([self.hist(g) for g in group])), strict=True):
                    self._cache[("otsu", g)] = r
        return self._cache[key]

    def top(self, c: str) -> int:
        def med():
            rows = max(1, self.f.h // TOP_FRACTION_DEN)
            part = self.chan8(c)[
                :rows
            ].ravel()  # sorted(part)[k] by a partial sort (fewer calls than a histogram)
            k = (part.size - 1) // 2
            return int(np.partition(part, k)[k])

        return self._memo(("top", c), med)

    def percentile(self, q: int) -> int:
        def pct():
            return lower_order_statistic(self.hist("y"), (q * (self.f.y8.size - 1)) // 100)

        return self._memo(("pct", q), pct)

    def sum(self, c: str, k: int) -> np.ndarray:
        return self._memo(("sum", c, k), lambda: box_sum(self.chan8(c), k))

    def straightness(self, c: str) -> np.float32:
        """Features 69-70: the RMS distance of Otsu's per-column sky counts from their best line, / H."""

        return self._memo(("straight", c), lambda: straight_line_rms(self.sky_counts(c).ravel(), self.f.h))

    def sky_counts(self, c: str) -> np.ndarray:
        """Each column's count of c8 > otsu(c8), exact int32 (1, W): features 66-70 start from it."""

        def counts():
            sky = cv2.compare(self.chan8(c), self.otsu(c), cv2.CMP_GT)  # 255 where c8 > t
            return cv2.reduce(sky, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S) // 255

        return self._memo(("skycount", c), counts)

    def hcol(self, c: str) -> np.ndarray:
        """C9(x): sums over the 9 columns around x (replicate) of each column's count of c8 > otsu(c8), int64 (W,)."""

        def cols():
            counts, rep = self.sky_counts(c), cv2.BORDER_REPLICATE
            return (
                cv2.boxFilter(counts, cv2.CV_32S, (HORIZON_COLS, 1), normalize=False, borderType=rep)
                .astype(np.int64)
                .ravel()
            )

        return self._memo(("hcol", c), cols)

    def sum_band(self, c: str, k: int, a: int, b: int) -> np.ndarray:
        """sum(c, k)[a:b] from rows a - k // 2 .. b + k // 2 only (replicate at the image's own edges)."""
        r, h = k // 2, self.f.h
        a0, b0 = max(0, a - r), min(h, b + r)
        return box_sum(self.chan8(c)[a0:b0], k)[a - a0 : b - a0]

    def std_band(self, a: int, b: int) -> np.ndarray:
        """std_key()[a:b] from rows a - 4 .. b + 4 only."""
        h = self.f.h
        a0, b0 = max(0, a - 4), min(h, b + 4)
        y = self.f.y8[a0:b0]
        s1 = box_sum(y, 9)
        sq = y.astype(np.int32)
        sq *= sq
        out = box_sum(sq, 9)
        out *= 81
        out -= s1 * s1
        return out[a - a0 : b - a0]

    def local_band(self, a: int, b: int) -> np.ndarray:
        """local_key()[a:b] from rows a - 16 .. b + 16 only."""
        return 1089 * self.f.y8[a:b].astype(np.int32) - self.sum_band("y", 33, a, b)

    def std_key(self) -> np.ndarray:
        """81 S9(y8^2) - S9(y8)^2, exact int32 (<= 81^2 255^2): feature 56's integer key."""

        def key():
            s1 = self.sum("y", 9)
            sq = self.f.y8.astype(np.int32)
            sq *= sq
            out = box_sum(sq, 9)
            out *= 81
            out -= s1 * s1
            return out

        return self._memo(("stdkey",), key)

    def local_key(self) -> np.ndarray:
        """1089 y8 - S33(y8), int32: feature 59's integer key."""
        return self._memo(("localkey",), lambda: 1089 * self.f.y8.astype(np.int32) - self.sum("y", 33))

    def above_le(self, c: str, k: int) -> np.ndarray:
        """uint8 mask, nonzero where A (the count of c8 <= otsu in the rows above) <= k."""
        ground = cv2.compare(self.chan8(c), self.otsu(c), cv2.CMP_LE)  # 255 where not sky
        integ = self._memo(("integ", c), lambda: cv2.integral(ground, sdepth=cv2.CV_32S))
        h, w = self.f.h, self.f.w
        above = cv2.subtract(integ[:h, 1:], integ[:h, :w])  # 255 A: column sums of the rows above
        return cv2.compare(above, 255 * k, cv2.CMP_LE)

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
        if fid in OTSU_STRAIGHT:
            return np.full((f.h, f.w), self.straightness(OTSU_STRAIGHT[fid]), np.float32)
        if fid in OTSU_HORIZON:
            csum = self.hcol(OTSU_HORIZON[fid])
            n = HORIZON_COLS * f.h
            table = _f32_div(np.arange(-n, n + 1), float(n))  # key -> f32(key / (9 H)) for every key
            key = csum[None, :] + (n - HORIZON_COLS * np.arange(f.h, dtype=np.int64)[:, None])
            return table[key]
        raise KeyError(f"unknown flight feature {fid}")
