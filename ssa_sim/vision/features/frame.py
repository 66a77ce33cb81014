"""The numpy features of one image: `Frame(rgb).feature(fid)`, the recipes of spec.py.

A Frame computes each intermediate (grey image, HSV, YCbCr, window sums, ...) at most once and shares it
between features; the patch features 10-16 are in patch.py, the flight features 35-70 in flight.py.
"""

from __future__ import annotations

from functools import cached_property

import cv2
import numpy as np

from ssa_sim.vision.features.flight import FlightFrame
from ssa_sim.vision.features.patch import PatchFeatures
from ssa_sim.vision.features.scratch import scratch
from ssa_sim.vision.features.spec import (
    BLUE_H_HI,
    BLUE_H_LO,
    BLUE_V_MIN,
    CORNER_BLOCK,
    FEATURE_NAMES,
    FISHER_WEIGHTS,
    HARRIS_K,
    PATCH,
    SOBEL_KSIZE,
    TAB,
)

_BORDER = cv2.BORDER_REFLECT_101
_L = PATCH * PATCH
_CORNER_SCALE = float((1 << (SOBEL_KSIZE - 1)) * CORNER_BLOCK * 255) ** 2


def _lut(img8: np.ndarray, table: np.ndarray) -> np.ndarray:
    return cv2.LUT(img8, table)


def _central_diff(img: np.ndarray, axis: int, absolute: bool) -> np.ndarray:
    """img(x-1) - img(x+1) along `axis` (1 = x, 0 = y) with reflect-101 borders (0 on the edge lines)."""
    pad = cv2.copyMakeBorder(img, 1 - axis, 1 - axis, axis, axis, _BORDER)
    h, w = img.shape
    if axis == 1:
        a, b = pad[:, 0:w], pad[:, 2 : w + 2]
    else:
        a, b = pad[0:h, :], pad[2 : h + 2, :]
    return cv2.absdiff(a, b) if absolute else cv2.subtract(a, b)


class Frame(PatchFeatures):
    """Lazily computed intermediates of one image; each is computed at most once."""

    def __init__(self, rgb: np.ndarray):
        self.rgb = rgb
        self.h, self.w = rgb.shape[:2]

    # --- colour -----------------------------------------------------------------------------------
    @cached_property
    def rgb8(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return tuple(cv2.split(self.rgb))

    @cached_property
    def ycc8(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(y8, cb8, cr8), each (H, W) uint8."""
        y8, cr8, cb8 = cv2.split(cv2.cvtColor(self.rgb, cv2.COLOR_RGB2YCrCb))
        return y8, cb8, cr8

    @property
    def y8(self) -> np.ndarray:
        return self.ycc8[0]

    @cached_property
    def hsv(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(H, S, V) float32 in [0, 1), [0, 1], [0, 1] (recipe in the module docstring).

        Integer numerators in int16 with OpenCV's masked copies (much cheaper than np.where here).
        """
        r8, g8, b8 = self.rgb8
        s16 = cv2.CV_16S
        v8 = cv2.max(cv2.max(r8, g8), b8)
        d8 = cv2.subtract(v8, cv2.min(cv2.min(r8, g8), b8))
        d = d8.astype(np.int16)
        num = cv2.add(cv2.subtract(r8, g8, dtype=s16), d * 4)  # blue is the maximum: 4d + (r - g)
        # Overwrite in priority order green, then red, so that red wins ties (as OpenCV).
        cv2.copyTo(cv2.add(cv2.subtract(b8, r8, dtype=s16), d * 2), cv2.compare(v8, g8, cv2.CMP_EQ), num)
        nr = cv2.subtract(g8, b8, dtype=s16)  # red is the maximum: g - b, wrapped to [0, 6d)
        d6 = d * 6
        cv2.copyTo(cv2.add(nr, d6), cv2.compare(nr, 0, cv2.CMP_LT), nr)
        cv2.copyTo(nr, cv2.compare(v8, r8, cv2.CMP_EQ), num)
        den = d6.astype(np.float32)
        den[d8 == 0] = 1.0  # num is 0 there: H = 0
        hue = num.astype(np.float32) / den
        vv = v8.astype(np.float32)
        vv[v8 == 0] = 1.0  # d is 0 there: S = 0
        return hue, d8.astype(np.float32) / vv, _lut(v8, TAB)

    def channel(self, name: str) -> np.ndarray:
        """A colour channel as float32 in [0, 1]: r g b h s v y cb cr."""
        if name in ("r", "g", "b"):
            return _lut(self.rgb8["rgb".index(name)], TAB)
        if name in ("h", "s", "v"):
            return self.hsv["hsv".index(name)]
        return _lut(self.ycc8[("y", "cb", "cr").index(name)], TAB)

    def channel8(self, name: str) -> np.ndarray | None:
        """The uint8 source of a channel that is TAB[uint8], else None."""
        if name in ("r", "g", "b"):
            return self.rgb8["rgb".index(name)]
        if name in ("y", "cb", "cr"):
            return self.ycc8[("y", "cb", "cr").index(name)]
        return None  # h, s, v come from the hsv tuple

    def fisher(self, name: str) -> np.ndarray:
        chans, weights, bias = FISHER_WEIGHTS[name]
        f = None
        for c, w in zip(chans, weights, strict=True):
            w32 = np.float32(w)
            src8 = self.channel8(c)
            # w * TAB[k] tabulated is the same float32 product as w * channel, computed per pixel
            term = _lut(src8, w32 * TAB) if src8 is not None else w32 * self.channel(c)
            f = term if f is None else f + term
        return f + np.float32(bias)

    # --- gradients ----------------------------------------------------------------------------------
    @cached_property
    def dxy8(self) -> tuple[np.ndarray, np.ndarray]:
        return _central_diff(self.y8, 1, True), _central_diff(self.y8, 0, True)

    @cached_property
    def dg_int(self) -> np.ndarray:
        dx8, dy8 = self.dxy8
        return cv2.add(dx8, dy8, dtype=cv2.CV_16U)

    @cached_property
    def blue_grad(self) -> tuple[np.ndarray, np.ndarray]:
        hue, sat, val = self.hsv
        keep = (hue > BLUE_H_LO) & (hue < BLUE_H_HI) & (val > BLUE_V_MIN)
        j = np.where(keep, sat, np.float32(0.0)).astype(np.float32)
        return _central_diff(j, 1, False), _central_diff(j, 0, False)

    # --- illuminance percentiles --------------------------------------------------------------------
    @cached_property
    def percentiles8(self) -> tuple[int, int]:
        """(p75_8, p0_8): lower order statistics of y8 (module docstring)."""
        hist = cv2.calcHist([self.y8], [0], None, [256], [0, 256]).ravel()
        cum = np.cumsum(hist.astype(np.int64))
        n = int(cum[-1])
        k75 = (3 * (n - 1)) // 4
        p75 = int(np.searchsorted(cum, k75, side="right"))
        p0 = int(np.searchsorted(cum, 0, side="right"))
        return p75, p0

    def relative_illuminance(self, pct8: int) -> np.ndarray:
        table = np.arange(256, dtype=np.float32) / np.float32(max(pct8, 1))
        return _lut(self.y8, table)

    # --- corners --------------------------------------------------------------------------------------
    @cached_property
    def structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a, b, c) of the structure tensor, double, in cv2.cornerHarris units for a [0, 1] image."""
        ix = cv2.Sobel(self.y8, cv2.CV_16S, 1, 0, ksize=SOBEL_KSIZE, borderType=_BORDER).astype(np.int32)
        iy = cv2.Sobel(self.y8, cv2.CV_16S, 0, 1, ksize=SOBEL_KSIZE, borderType=_BORDER).astype(np.int32)
        k = (CORNER_BLOCK, CORNER_BLOCK)
        sums = []
        for tag, p in (("c.a", ix * ix), ("c.b", ix * iy), ("c.c", iy * iy)):
            box = cv2.boxFilter(p, -1, k, normalize=False, borderType=_BORDER)  # exact int32 (< 9.4e6)
            sums.append(np.divide(box, _CORNER_SCALE, out=scratch(tag, box.shape)))
        return sums[0], sums[1], sums[2]

    def harris(self) -> np.ndarray:
        a, b, c = self.structure
        t1 = np.multiply(a, c, out=scratch("c.t1", a.shape))
        t2 = np.multiply(b, b, out=scratch("c.t2", a.shape))
        t1 -= t2  # a*c - b*b
        np.add(a, c, out=t2)
        t3 = np.multiply(t2, HARRIS_K, out=scratch("c.t3", a.shape))
        t3 *= t2  # (k*(a+c))*(a+c)
        t1 -= t3
        return t1.astype(np.float32)

    def shi_tomasi(self) -> np.ndarray:
        a, b, c = self.structure
        ah = np.multiply(a, 0.5, out=scratch("c.t1", a.shape))
        ch = np.multiply(c, 0.5, out=scratch("c.t2", a.shape))
        d = np.subtract(ah, ch, out=scratch("c.t3", a.shape))
        d *= d
        bb = np.multiply(b, b, out=scratch("c.t4", a.shape))
        d += bb  # (ah - ch)^2 + b*b
        np.sqrt(d, out=d)
        ah += ch
        ah -= d
        return ah.astype(np.float32)

    # --- dispatch -------------------------------------------------------------------------------------
    @cached_property
    def flight(self) -> FlightFrame:
        return FlightFrame(self)

    def plane(self, fid: int) -> np.ndarray:
        """feature(fid) as a contiguous float32 plane, computed once per frame."""
        planes = self.__dict__.setdefault("_planes", {})
        if fid not in planes:
            planes[fid] = np.ascontiguousarray(self.feature(fid), dtype=np.float32)
        return planes[fid]

    def feature(self, fid: int) -> np.ndarray:
        if fid > 34:
            return self.flight.feature(fid)
        name = FEATURE_NAMES[fid]
        if fid <= 9:
            return self.channel(name)
        if fid == 10:
            return self.s1.astype(np.float32) / np.float32(_L * 255)
        if fid == 11:
            return np.sqrt(self.var, out=scratch("tmp", self.var.shape)).astype(np.float32)
        if fid == 12:
            t = np.add(self.var, 1.0, out=scratch("tmp", self.var.shape))
            np.divide(1.0, t, out=t)
            np.subtract(1.0, t, out=t)
            return t.astype(np.float32)
        if fid == 13:
            return self.third_moment()
        if fid == 14:
            return self.uniformity()
        if fid == 15:
            return self.entropy()
        if fid == 16:
            return self.texture_sum().astype(np.float32) / np.float32((_L - 1) * 255)
        if fid == 17:
            col = np.arange(self.h, dtype=np.float32) / np.float32(self.h)
            return np.repeat(col[:, None], self.w, axis=1)
        if fid in (18, 19):
            return _lut(self.dxy8[fid - 18], TAB)
        if fid == 20:
            return self.dg_int.astype(np.float32) / np.float32(255.0)
        if fid == 21:
            top = int(self.dg_int.max())
            if top == 0:
                return np.zeros((self.h, self.w), np.float32)
            return self.dg_int.astype(np.float32) / np.float32(top)
        if fid in (22, 23):
            return self.blue_grad[fid - 22]
        if fid == 24:
            dbx, dby = self.blue_grad
            return np.abs(dbx) + np.abs(dby)
        if fid == 25:
            return self.relative_illuminance(self.percentiles8[0])
        if fid == 26:
            return self.relative_illuminance(self.percentiles8[1])
        if fid == 27:
            return self.harris()
        if fid == 28:
            return self.shi_tomasi()
        if fid == 29:
            half = np.float32(0.5)
            dcb = self.channel("cb") - half
            dcr = self.channel("cr") - half
            return dcb * dcb + dcr * dcr
        return self.fisher(name)
