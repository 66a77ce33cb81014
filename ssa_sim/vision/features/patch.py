"""The numpy patch features 10-16 (5x5 windows of grey values): the recipes of spec.py, as a mixin of Frame."""

from __future__ import annotations

from functools import cached_property

import cv2
import numpy as np

from ssa_sim.vision.features.scratch import scratch
from ssa_sim.vision.features.spec import ENTROPY_TERM, N_BINS, PATCH

_BORDER = cv2.BORDER_REFLECT_101
_L = PATCH * PATCH
_BIN_OF = np.minimum((10 * np.arange(256)) // 255, N_BINS - 1).astype(np.uint8)
# Packed one-hot LUTs: grey value v -> 1 if it falls in bin k, 256 if in bin k + 5 (k = 0..4).
_ONEHOT_PAIRS = [((_BIN_OF == k) + 256 * (_BIN_OF == k + 5)).astype(np.uint16) for k in range(N_BINS // 2)]
_SQUARE_U16 = np.zeros(256, np.uint16)
_SQUARE_U16[: _L + 1] = np.arange(_L + 1) ** 2
_ENTROPY_LUT = np.zeros(256, np.float64)
_ENTROPY_LUT[: _L + 1] = ENTROPY_TERM
# The 12 offsets of one half of the 5x5 neighbourhood; the other half is their mirror image.
_HALF_OFFSETS = [(dy, dx) for dy in range(0, 3) for dx in range(-2, 3) if dy > 0 or dx > 0]


def _lut(img8: np.ndarray, table: np.ndarray) -> np.ndarray:
    return cv2.LUT(img8, table)


def _uniformity_total(pairs: list[np.ndarray], h: int, w: int) -> np.ndarray:
    """sum_b c_b^2 from the five packed bin-count pairs (PatchFeatures.bin_counts), uint16 (h, w)."""
    acc = None
    for pair in pairs:
        sq = _lut(pair.reshape(h, 2 * w), _SQUARE_U16)  # c^2 <= 625, exact in uint16
        acc = sq if acc is None else cv2.add(acc, sq)
    return cv2.add(acc[:, 0::2], acc[:, 1::2])


def _texture_sum(pad2: np.ndarray, h: int, w: int) -> np.ndarray:
    """T of the h x w centres of a (h + 4, w + 4) uint16 padded grey block (see PatchFeatures.texture_sum)."""
    wp = w + 4
    f = np.ascontiguousarray(pad2).reshape(1, -1)  # one row: OpenCV reads a short 1-D array as a scalar
    n = f.shape[1]
    lo, hi = 2 * wp + 2, n - (2 * wp + 2)  # flat range covering every centre (plus pad columns)
    acc = np.zeros((1, n), np.uint16)
    part = acc[:, lo:hi]
    for dy, dx in _HALF_OFFSETS:
        o = dy * wp + dx
        e = cv2.absdiff(f[:, o:], f[:, : n - o])  # e[k] = |f[k+o] - f[k]|
        cv2.add(part, e[:, lo:hi], dst=part)
        cv2.add(part, e[:, lo - o : hi - o], dst=part)
    return acc.reshape(h + 4, wp)[2 : h + 2, 2 : w + 2]


class PatchFeatures:
    """Window sums and features 10-16 of a Frame (needs its y8, h and w); each computed at most once."""

    # --- patch features ---------------------------------------------------------------------------
    @cached_property
    def pad2(self) -> np.ndarray:
        """y8 padded by 2 pixels (reflect-101), as uint16 so that sums of differences do not overflow."""
        return self.pad8.astype(np.uint16)

    @cached_property
    def s1(self) -> np.ndarray:
        return cv2.boxFilter(self.y8, cv2.CV_32S, (PATCH, PATCH), normalize=False, borderType=_BORDER)

    @cached_property
    def s2(self) -> np.ndarray:
        sq = self.y8.astype(np.int32)
        sq *= sq
        return cv2.boxFilter(sq, -1, (PATCH, PATCH), normalize=False, borderType=_BORDER)

    @cached_property
    def q_int(self) -> np.ndarray:
        """25 S2 - S1^2 (<= 40640625, exact in int32): L^2 255^2 times the window variance."""
        num = self.s2 * _L
        num -= self.s1 * self.s1
        return num

    @cached_property
    def var(self) -> np.ndarray:
        """Window variance (double): the numerator 25 S2 - S1^2 <= 40640625 is exact in int32."""
        num = self.q_int
        return np.divide(num, float(_L * _L * 255 * 255), out=scratch("var", num.shape))

    def third_moment(self) -> np.ndarray:
        """(625 S3 - 75 S1 S2 + 2 S1^3) / (25^3 255^3): every partial result is an integer below 2^53, so
        the double arithmetic is exact whatever the order."""
        y = self.y8.astype(np.int32)
        s3 = cv2.boxFilter(y * y * y, -1, (PATCH, PATCH), normalize=False, borderType=_BORDER)
        shape = s3.shape
        num = np.multiply(s3, float(_L * _L), out=scratch("t.num", shape))
        tmp = np.multiply(self.s1, self.s2, out=scratch("t.tmp", shape), dtype=np.float64)
        tmp *= 3 * _L
        num -= tmp
        np.multiply(self.s1, self.s1, out=tmp, dtype=np.float64)
        tmp *= self.s1
        tmp *= 2.0
        num += tmp
        num /= float(_L**3 * 255**3)
        return num.astype(np.float32)

    @cached_property
    def bin_counts(self) -> list[np.ndarray]:
        """Per-window counts of the 10 bins, packed two per uint16: list k = 0..4 of (H, W, 2) uint8 views
        whose [..., 0] is c_k and [..., 1] is c_{k+5} (little-endian bytes; counts <= 25 never carry)."""
        out = []
        for table in _ONEHOT_PAIRS:
            packed = cv2.boxFilter(
                _lut(self.y8, table), -1, (PATCH, PATCH), normalize=False, borderType=_BORDER
            )
            out.append(packed.view(np.uint8).reshape(self.h, self.w, 2))
        return out

    @cached_property
    def uniformity_total(self) -> np.ndarray:
        """sum_b c_b^2 (<= 625) per window, uint16: feature 14's integer key."""
        return _uniformity_total(self.bin_counts, self.h, self.w)

    @cached_property
    def pad8(self) -> np.ndarray:
        """y8 padded by 2 pixels (reflect-101), uint8."""
        return cv2.copyMakeBorder(self.y8, 2, 2, 2, 2, _BORDER)

    def uniformity_band(self, a: int, b: int) -> np.ndarray:
        """uniformity_total[a:b] from the padded rows a .. b + 3 only (window sums of the valid part)."""
        rows = self.pad8[a : b + 4]
        pairs = []
        for table in _ONEHOT_PAIRS:
            full = cv2.boxFilter(_lut(rows, table), -1, (PATCH, PATCH), normalize=False, borderType=_BORDER)
            pairs.append(np.ascontiguousarray(full[2:-2, 2:-2]).view(np.uint8).reshape(b - a, self.w, 2))
        return _uniformity_total(pairs, b - a, self.w)

    def uniformity(self) -> np.ndarray:
        # f32(total / 625.0) equals the float32 division for every total in 0..625 (checked in the tests)
        return self.uniformity_total.astype(np.float32) / np.float32(_L * _L)

    def entropy(self) -> np.ndarray:
        h, w = self.h, self.w
        acc = scratch("e.acc", (h, w))
        term = scratch("e.term", (h, w, 2))
        flat = term.reshape(h, 2 * w)
        # bins in order 0..9 (the summation order is part of the contract): low halves, then high halves
        for half in (0, 1):
            for k, pair in enumerate(self.bin_counts):
                cv2.LUT(pair.reshape(h, 2 * w), _ENTROPY_LUT, dst=flat)
                if half == 0 and k == 0:
                    np.copyto(acc, term[:, :, 0])
                else:
                    acc += term[:, :, half]
        return acc.astype(np.float32)

    def band(self, key, y0: int, y1: int, rows_of):
        """Rows y0:y1 of a per-pixel plane, `rows_of(a, b)` computing rows a:b of it alone; cached per key,
        a request beyond the cached rows computes only the missing ones."""
        bands = self.__dict__.setdefault("_bands", {})
        got = bands.get(key)
        if got is None:
            got = bands[key] = (y0, y1, rows_of(y0, y1))
        elif got[0] > y0 or got[1] < y1:
            a, b, arr = got
            parts = ([rows_of(y0, a)] if y0 < a else []) + [arr] + ([rows_of(b, y1)] if y1 > b else [])
            got = bands[key] = (min(a, y0), max(b, y1), np.concatenate(parts))
        return got[2][y0 - got[0] : y1 - got[0]]

    def band_le(self, key, rows, rows_of, bound: int) -> np.ndarray:
        """uint8 (H, W) mask, 255 where the band plane (see band) is <= bound, on rows `rows` (None: all)."""
        y0, y1 = rows if rows is not None else (0, self.h)
        out = np.zeros((self.h, self.w), np.uint8)
        if y1 > y0:
            cv2.compare(self.band(key, y0, y1, rows_of), bound, cv2.CMP_LE, dst=out[y0:y1])
        return out

    def texture_band(self, a: int, b: int) -> np.ndarray:
        """texture_sum()[a:b], computed on those rows only."""
        return _texture_sum(self.pad2[a : b + 4], b - a, self.w)

    def texture_rows(self, y0: int, y1: int) -> np.ndarray:
        """texture_sum()[y0:y1], cached (see band)."""
        return self.band("T", y0, y1, self.texture_band)

    def texture_sum(self) -> np.ndarray:
        """T = sum of |y8_i - y8_centre| over the 24 neighbours, (H, W) uint16 (max 6120).

        Works on the flattened padded image, where a 2-D offset (dy, dx) is the 1-D offset o = dy*Wp + dx.
        Each of the 12 half-plane offsets gives one absolute-difference image E_o(k) = |f(k+o) - f(k)|;
        the centre k collects E_o(k) (the +o neighbour) and E_o(k-o) (the -o neighbour). 12 absdiffs and
        24 adds of whole-frame vectors keep the Python call count (the real cost at 160x120) low.
        """
        return _texture_sum(self.pad2, self.h, self.w)
