"""The 34 per-pixel appearance features of de Croon et al., section 3.2, for whole images.

`compute_features(rgb, ids)` returns an (H, W, len(ids)) float32 array; only the intermediates the
requested ids need are computed, and they are shared between features (grey image, HSV, YCbCr, patch sums).

Every feature is defined by an exact, integer-first recipe so that a C port can reproduce it bit for bit
(IEEE float32/float64 arithmetic, no FMA contraction: compile with `-ffp-contract=off`, no fast-math).
The recipes below are the contract; the numpy code follows them literally.

Notation: r8, g8, b8 are the uint8 input channels. ``TAB[k] = (float)k / 255.0f`` (float32 division).
"f32(x)" rounds a double to float32. Border handling everywhere is reflect-101 (OpenCV's BORDER_DEFAULT:
``... 2 1 | 0 1 2 ... W-1 | W-2 ...``), so 3-pixel differences are 0 on the outermost rows/columns.

Colour (one value per pixel, from the pixel's own r8, g8, b8):
  1-3   R, G, B = TAB[r8], TAB[g8], TAB[b8].
  4-6   HSV, computed from integers. v8 = max(r8,g8,b8), m8 = min, d = v8 - m8.
        V = TAB[v8];  S = d==0 ? 0 : f32 division (float)d / (float)v8  (v8 > 0 whenever d > 0).
        H (fraction of the full circle, in [0, 1)): d==0 -> 0; else num / (6 d) as one float32 division
        (float)num / (float)(6 d), with num = (g8-b8) (+6d if negative) when v8 == r8; else
        num = 2d + (b8-r8) when v8 == g8; else num = 4d + (r8-g8). (Same hue as OpenCV's RGB2HSV.)
  7-9   YCbCr, ITU-R BT.601 full range as OpenCV's integer RGB->YCrCb (identical to JPEG's):
        y8  = (4899 r8 + 9617 g8 + 1868 b8 + 8192) >> 14
        cr8 = clamp(((r8 - y8) * 11682 + (128 << 14) + 8192) >> 14, 0, 255)   (>> is floor division)
        cb8 = clamp(((b8 - y8) * 9241  + (128 << 14) + 8192) >> 14, 0, 255)
        Y, Cb, Cr = TAB[y8], TAB[cb8], TAB[cr8]; neutral grey has Cb = Cr = 128/255 (not exactly 0.5).
  29    grayness g = (Cb - 0.5f)*(Cb - 0.5f) + (Cr - 0.5f)*(Cr - 0.5f), float32.
  30-34 Fisher discriminants, float32, evaluated left to right with float32 weights:
        f = w0*c0; f = f + w1*c1; f = f + w2*c2 (if any); f = f + bias.  (weights: FISHER_WEIGHTS)

The grey image p is the Y channel: p = TAB[y8] (NOT OpenCV's RGB2GRAY, which rounds differently).

Patch features on the 5x5 neighbourhood of grey values (L = 25), from exact integer window sums
S1 = sum y8, S2 = sum y8^2, S3 = sum y8^3 (reflect-101 borders; int64 is enough), all finished in double:
  10 mean m = f32(S1 / 6375.0)                                       (6375 = 25 * 255)
  11 std  s = f32(sqrt(var)),  var = (25 S2 - S1^2) / 40640625.0      (40640625 = 25^2 * 255^2)
  12 smoothness q = f32(1.0 - 1.0 / (1.0 + var))
  13 third moment t = f32((625 S3 - 75 S1 S2 + 2 S1^3) / 259083984375.0)   (= 25^3 * 255^3)
  14 uniformity u = f32(sum_b c_b^2 / 625.0), c_b = count of window pixels in bin b
  15 entropy e = f32(sum over b = 0..9 in order of h[c_b]), h[c] = -(c/25.0) * log(c/25.0) (natural log,
     double, h[0] = 0). Bins: 10 bins on [0, 1]: b = min((10 * y8) // 255, 9).
  16 texture x = f32(T / 6120.0), T = sum over the 24 neighbours |y8_i - y8_centre| (6120 = 24 * 255).
  (For 10 and 16, f32(k / D) equals the float32 division (float)k / (float)D for every possible k; the code
  uses the latter, the tests check the identity exhaustively.)
Position:
  17 relative y = (float)row / (float)H, row 0 at the top.
Gradients of grey (3-pixel central differences, reflect-101):
  18 dx = TAB[|y8(x-1) - y8(x+1)|];  19 dy = TAB[|y8(y-1) - y8(y+1)|]
  20 dg = (float)(dx8 + dy8) / 255.0f;  21 rdg = (float)(dx8 + dy8) / (float)max(dx8 + dy8), 0 if max is 0.
Blue spectrum (float32): J = (H > 0.475f && H < 0.650f && V > 0.15f) ? S : 0
  22 dbx = J(x-1) - J(x+1);  23 dby = J(y-1) - J(y+1);  24 dbg = |dbx| + |dby|.
Relative illuminance, with order statistics of y8 over the whole image (N pixels, "lower" percentile):
  p75_8 = sorted(y8)[floor(0.75 (N-1))] (integer arithmetic: (3 (N-1)) // 4), p0_8 = min(y8).
  25 i1 = (float)y8 / (float)max(p75_8, 1);  26 i2 = (float)y8 / (float)max(p0_8, 1)  (guard: a 0
  percentile counts as 1, i.e. 1/255).
Corners (OpenCV's cornerHarris / cornerMinEigenVal on the grey image, blockSize 3, Sobel ksize 3, k=0.04,
recomputed exactly): Ix, Iy = 3x3 Sobel of y8 (integers, reflect-101); Sxx, Sxy, Syy = 3x3 window sums of
Ix^2, Ix Iy, Iy^2 (reflect-101 over the product images); a = Sxx/c, b = Sxy/c, cc = Syy/c in double,
c = (4*3*255)^2 = 9363600.
  27 harris = f32(a*cc - b*b - 0.04*(a+cc)*(a+cc))
  28 shi_tomasi = f32((a/2 + cc/2) - sqrt((a/2 - cc/2)^2 + b*b))
These agree with cv2.cornerHarris / cv2.cornerMinEigenVal on the float32 grey image to float32 rounding.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from functools import cached_property

import cv2
import numpy as np

from ssa_sim.errors import InputError

FEATURE_NAMES: dict[int, str] = {
    1: "r",
    2: "g",
    3: "b",
    4: "h",
    5: "s",
    6: "v",
    7: "y",
    8: "cb",
    9: "cr",
    10: "patch_mean",
    11: "patch_std",
    12: "patch_smoothness",
    13: "patch_third_moment",
    14: "patch_uniformity",
    15: "patch_entropy",
    16: "patch_texture",
    17: "rel_y",
    18: "dx",
    19: "dy",
    20: "dg",
    21: "rdg",
    22: "dbx",
    23: "dby",
    24: "dbg",
    25: "i1",
    26: "i2",
    27: "harris",
    28: "shi_tomasi",
    29: "grayness",
    30: "fd_rgb",
    31: "fd_hsv",
    32: "fd_hs",
    33: "fd_ycbcr",
    34: "fd_cbcr",
}
# Features 35-59 (issue #11, not the paper's): frame-adaptive and wider context, see flight_features.py.
from ssa_sim.vision.flight_features import FLIGHT_IDS, FLIGHT_NAMES, RGB_BASED  # noqa: E402

PAPER_NAMES: dict[int, str] = dict(FEATURE_NAMES)
FEATURE_NAMES.update(FLIGHT_NAMES)
_INDEX = {name: i for i, name in FEATURE_NAMES.items()}

ALL_FEATURES: tuple[int, ...] = tuple(range(1, 35))
HSV_FEATURES: tuple[int, ...] = (4, 5, 6)
NO_Y_FEATURES: tuple[int, ...] = tuple(i for i in ALL_FEATURES if i != 17)
# Features the paper's BlackFin tree may use (YCbCr-derived): 7-16, 18-21, 25-29, 33-34.
BF_FEATURES: tuple[int, ...] = (*range(7, 17), *range(18, 22), *range(25, 30), 33, 34)
# The flight trees' candidates: all of them, and the subset a DSP would run on its YCbCr frame at 10,000
# frames/s: Cb, Cr, texture and FD_CbCr of the paper's BF set, and frame-adaptive features from one Otsu
# threshold on Y (36, 61, 64, 67) and one on Cb (37), the top-row median of Y, Y against p90, 9x9 windows
# only. Not the absolute percentiles 41-43: with them the tree called every frame whose p90 grey was
# below 0.73 dark and its sky ground, which a deep-blue rendered clear sky (low luma) is (docs/segmentation.md).
FLIGHT_FEATURES: tuple[int, ...] = (*ALL_FEATURES, *FLIGHT_IDS)
FLIGHT_BF_FEATURES: tuple[int, ...] = (8, 9, 16, 34, 36, 37, 39, 44, 48, 56, 61, 62, 64, 67, 68)
assert not set(FLIGHT_BF_FEATURES) & set(RGB_BASED)

# Fisher-discriminant weights of the paper: (channel names, weights, bias). The paper prints "FD_SV" for
# feature 32, but its formula uses H and S.
FISHER_WEIGHTS: dict[str, tuple[tuple[str, ...], tuple[float, ...], float]] = {
    "fd_rgb": (("r", "g", "b"), (-3.77, -1.25, 12.40), -4.62),
    "fd_hsv": (("h", "s", "v"), (3.35, 2.55, 8.58), -7.51),
    "fd_hs": (("h", "s"), (2.77, 0.83), -1.40),
    "fd_ycbcr": (("y", "cb", "cr"), (8.60, 25.50, -5.10), -15.45),
    "fd_cbcr": (("cb", "cr"), (19.75, -4.46), -8.18),
}

PATCH = 5  # l: the patch side; L = 25 pixels
N_BINS = 10  # histogram bins on [0, 1] for uniformity and entropy
HARRIS_K = 0.04
CORNER_BLOCK = 3
SOBEL_KSIZE = 3
BLUE_H_LO, BLUE_H_HI, BLUE_V_MIN = np.float32(0.475), np.float32(0.650), np.float32(0.15)

_BORDER = cv2.BORDER_REFLECT_101
TAB = np.arange(256, dtype=np.float32) / np.float32(255.0)  # uint8 value -> [0, 1], float32 division
_L = PATCH * PATCH
_BIN_OF = np.minimum((10 * np.arange(256)) // 255, N_BINS - 1).astype(np.uint8)
# Packed one-hot LUTs: grey value v -> 1 if it falls in bin k, 256 if in bin k + 5 (k = 0..4).
_ONEHOT_PAIRS = [((_BIN_OF == k) + 256 * (_BIN_OF == k + 5)).astype(np.uint16) for k in range(N_BINS // 2)]
with np.errstate(divide="ignore", invalid="ignore"):
    _P = np.arange(_L + 1, dtype=np.float64) / float(_L)
    _ENTROPY_TERM = np.where(_P > 0, -_P * np.log(np.where(_P > 0, _P, 1.0)), 0.0)  # h[c], c = 0..25
_SQUARE_U16 = np.zeros(256, np.uint16)
_SQUARE_U16[: _L + 1] = np.arange(_L + 1) ** 2
_ENTROPY_LUT = np.zeros(256, np.float64)
_ENTROPY_LUT[: _L + 1] = _ENTROPY_TERM
# The 12 offsets of one half of the 5x5 neighbourhood; the other half is their mirror image.
_HALF_OFFSETS = [(dy, dx) for dy in range(0, 3) for dx in range(-2, 3) if dy > 0 or dx > 0]
_CORNER_SCALE = float((1 << (SOBEL_KSIZE - 1)) * CORNER_BLOCK * 255) ** 2


_SCRATCH = threading.local()


def _scratch(tag: str, shape: tuple[int, ...], dtype=np.float64) -> np.ndarray:
    """A reusable per-thread work array (never returned to callers).

    Double-precision frames of 160x120 are above glibc's mmap threshold: allocated fresh, each costs ~40
    page faults, which on this class of machine is more than the arithmetic. Internal temporaries reuse
    these buffers instead. Each tag is used by one intermediate at a time within a frame.
    """
    pool = getattr(_SCRATCH, "pool", None)
    if pool is None:
        pool = _SCRATCH.pool = {}
    buf = pool.get(tag)
    if buf is None or buf.shape != shape or buf.dtype != dtype:
        buf = pool[tag] = np.empty(shape, dtype)  # one buffer per tag: memory stays bounded
    return buf


def feature_index(name: str) -> int:
    """The number (1..34: the paper's; 35..59: flight_features.py) of the feature called `name`."""
    try:
        return _INDEX[name]
    except KeyError:
        raise KeyError(f"unknown feature name {name!r}; known: {sorted(_INDEX)}") from None


def check_rgb(rgb: np.ndarray, source: str | None = None) -> np.ndarray:
    """Validate an (H, W, 3) uint8 RGB image (H, W >= 3); returns it C-contiguous."""
    if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        shape = getattr(rgb, "shape", None)
        dtype = getattr(rgb, "dtype", None)
        raise InputError(source, None, f"expected an HxWx3 uint8 RGB image, got shape {shape} dtype {dtype}")
    if rgb.shape[0] < 3 or rgb.shape[1] < 3:
        raise InputError(source, None, f"image {rgb.shape[1]}x{rgb.shape[0]} is too small (min 3x3)")
    return np.ascontiguousarray(rgb)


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


def _uniformity_total(pairs: list[np.ndarray], h: int, w: int) -> np.ndarray:
    """sum_b c_b^2 from the five packed bin-count pairs (_Frame.bin_counts), uint16 (h, w)."""
    acc = None
    for pair in pairs:
        sq = _lut(pair.reshape(h, 2 * w), _SQUARE_U16)  # c^2 <= 625, exact in uint16
        acc = sq if acc is None else cv2.add(acc, sq)
    return cv2.add(acc[:, 0::2], acc[:, 1::2])


def _texture_sum(pad2: np.ndarray, h: int, w: int) -> np.ndarray:
    """T of the h x w centres of a (h + 4, w + 4) uint16 padded grey block (see _Frame.texture_sum)."""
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


class _Frame:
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
        return np.divide(num, float(_L * _L * 255 * 255), out=_scratch("var", num.shape))

    def third_moment(self) -> np.ndarray:
        """(625 S3 - 75 S1 S2 + 2 S1^3) / (25^3 255^3): every partial result is an integer below 2^53, so
        the double arithmetic is exact whatever the order."""
        y = self.y8.astype(np.int32)
        s3 = cv2.boxFilter(y * y * y, -1, (PATCH, PATCH), normalize=False, borderType=_BORDER)
        shape = s3.shape
        num = np.multiply(s3, float(_L * _L), out=_scratch("t.num", shape))
        tmp = np.multiply(self.s1, self.s2, out=_scratch("t.tmp", shape), dtype=np.float64)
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
        acc = _scratch("e.acc", (h, w))
        term = _scratch("e.term", (h, w, 2))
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
            sums.append(np.divide(box, _CORNER_SCALE, out=_scratch(tag, box.shape)))
        return sums[0], sums[1], sums[2]

    def harris(self) -> np.ndarray:
        a, b, c = self.structure
        t1 = np.multiply(a, c, out=_scratch("c.t1", a.shape))
        t2 = np.multiply(b, b, out=_scratch("c.t2", a.shape))
        t1 -= t2  # a*c - b*b
        np.add(a, c, out=t2)
        t3 = np.multiply(t2, HARRIS_K, out=_scratch("c.t3", a.shape))
        t3 *= t2  # (k*(a+c))*(a+c)
        t1 -= t3
        return t1.astype(np.float32)

    def shi_tomasi(self) -> np.ndarray:
        a, b, c = self.structure
        ah = np.multiply(a, 0.5, out=_scratch("c.t1", a.shape))
        ch = np.multiply(c, 0.5, out=_scratch("c.t2", a.shape))
        d = np.subtract(ah, ch, out=_scratch("c.t3", a.shape))
        d *= d
        bb = np.multiply(b, b, out=_scratch("c.t4", a.shape))
        d += bb  # (ah - ch)^2 + b*b
        np.sqrt(d, out=d)
        ah += ch
        ah -= d
        return ah.astype(np.float32)

    # --- dispatch -------------------------------------------------------------------------------------
    @cached_property
    def flight(self):
        from ssa_sim.vision.flight_features import FlightFrame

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
            return np.sqrt(self.var, out=_scratch("tmp", self.var.shape)).astype(np.float32)
        if fid == 12:
            t = np.add(self.var, 1.0, out=_scratch("tmp", self.var.shape))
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


# --- threshold tests for the numpy backend's tree walk (segmenter.Segmenter.segment) --------------------
# `threshold_test(fid, t)` gives a function (frame, rows) -> the test `feature fid <= t` over the frame: a
# bool when it is one value for the whole frame, else a uint8 (H, W) plane, 255 where it holds, 0 elsewhere (0
# outside `rows`, a (y0, y1) band the caller needs, for tests marked `rows_hint`). Where a feature is a
# non-decreasing function f of an exact integer key (features 1-3, 7-10, 11, 12, 14, 16, 18, 19 here; the
# C export's INT_KEYS, and flight_features.threshold_test), the key is compared with the largest key whose f
# is <= t, found once: the decision of the float32 test bit for bit, without the float plane.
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


_U8_SOURCE = {1: ("rgb8", 0), 2: ("rgb8", 1), 3: ("rgb8", 2), 7: ("ycc8", 0), 8: ("ycc8", 1), 9: ("ycc8", 2)}
_U8_SOURCE.update({18: ("dxy8", 0), 19: ("dxy8", 1)})
_INT_KEY_PLANE = {10: "s1", 11: "q_int", 12: "q_int", 14: "uniformity_total"}


def threshold_test(fid: int, t):
    """The test `feature fid <= t` (t float32) as a function (frame, rows) -> bool or uint8 mask (above)."""
    t = np.float32(t)
    if fid > 34:
        from ssa_sim.vision.flight_features import threshold_test as flight_test

        return flight_test(fid, t)
    if fid in _U8_SOURCE:
        attr, j = _U8_SOURCE[fid]
        b = int(np.searchsorted(TAB, t, side="right")) - 1  # TAB is increasing

        def test(frame, rows=None):
            return key_le(getattr(frame, attr)[j], b, 0, 255)

        return test
    if fid in _INT_KEY_PLANE or fid == 16:
        from ssa_sim.vision.cfeatures import INT_KEYS, int_bound

        b, kmax = int_bound(fid, t), INT_KEYS[fid][1]
        if fid in (14, 16):  # window features: on the rows the node's pixels span
            key = "T" if fid == 16 else "U"

            def test(frame, rows=None):
                if b < 0 or b >= kmax:
                    return b >= kmax
                return frame.band_le(key, rows, frame.texture_band if fid == 16 else frame.uniformity_band, b)

            test.rows_hint = True
            return test
        attr = _INT_KEY_PLANE[fid]

        def test(frame, rows=None):
            if b < 0 or b >= kmax:
                return b >= kmax
            return key_le(getattr(frame, attr), b, 0, kmax)

        return test
    thr = float(t)

    def test(frame, rows=None):
        return cv2.compare(frame.plane(fid), thr, cv2.CMP_LE)

    return test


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
    frame = _Frame(check_rgb(rgb))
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
    return _Frame(check_rgb(rgb)).y8


def hsv_float(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(H, S, V) float32 planes of the exact recipe (H as a fraction of the circle)."""
    return _Frame(check_rgb(rgb)).hsv


def entropy_term(count: int) -> float:
    """h[c] = -(c/25) ln(c/25) (0 for c = 0), c = 0..25: the exact double the code uses (the table
    _ENTROPY_TERM, computed with numpy's log); ports should embed these values rather than call log."""
    if not 0 <= count <= _L:
        raise ValueError(f"count must be in 0..{_L}, got {count}")
    return float(_ENTROPY_TERM[count])


def _benchmark(argv: Sequence[str] | None = None) -> int:
    """`python -m ssa_sim.vision.features [--size WxH] [--repeats N]`: per-frame feature timings.

    Prints, per frame, the median and minimum wall time over repeats and the median CPU time of the
    process (all threads), for: the paper's BF-tree features, the BF candidate set, all 34, and each
    feature alone; ends with one line `bf_features_us <median wall time>`. Pin it to one core
    (`taskset -c 0`); on a loaded machine the CPU time is the steadier figure.
    """
    import argparse
    import time

    ap = argparse.ArgumentParser(prog="python -m ssa_sim.vision.features")
    ap.add_argument("--size", default="160x120")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--frames", type=int, default=100)
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    rng = np.random.default_rng(0)
    img = cv2.GaussianBlur(rng.integers(0, 256, (h, w, 3), dtype=np.uint8), (7, 7), 2.0)

    def per_frame_us(fn, frames: int) -> tuple[float, float, float]:
        for _ in range(frames):  # warm-up: allocator and caches settle over the first calls
            fn()
        wall, cpu = [], []
        for _ in range(args.repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(frames):
                fn()
            wall.append((time.perf_counter() - t0) / frames * 1e6)
            cpu.append((time.process_time() - c0) / frames * 1e6)
        return float(np.median(wall)), float(np.min(wall)), float(np.median(cpu))

    paper_bf = [feature_index(n) for n in ("fd_ycbcr", "fd_cbcr", "patch_texture", "cr", "i1")]
    buf = np.empty((h, w, len(paper_bf)), np.float32)
    rows = [
        ("paper BF-tree set (planes)", lambda: feature_planes(img, paper_bf), args.frames),
        (
            "paper BF-tree set (compute_features, out=)",
            lambda: compute_features(img, paper_bf, out=buf),
            args.frames,
        ),
        (
            "paper BF-tree set (compute_features, new array)",
            lambda: compute_features(img, paper_bf),
            args.frames,
        ),
        (
            "BF candidates 7-16,18-21,25-29,33-34 (planes)",
            lambda: feature_planes(img, BF_FEATURES),
            args.frames // 5,
        ),
        ("all 34 (planes)", lambda: feature_planes(img, ALL_FEATURES), args.frames // 5),
    ]
    print(f"feature timings per {w}x{h} frame over {args.repeats} repeats, microseconds:")
    print(f"  {'':50s} {'wall med':>9s} {'wall min':>9s} {'cpu med':>9s}")
    for _label, fn, frames in rows:  # settle the allocator on the largest working set first
        for _ in range(max(frames, 1)):
            fn()
    results = {}
    for label, fn, frames in rows:
        results[label] = r = per_frame_us(fn, max(frames, 1))
        print(f"  {label:50s} {r[0]:9.1f} {r[1]:9.1f} {r[2]:9.1f}")
    for fid in ALL_FEATURES:
        r = per_frame_us(lambda fid=fid: feature_planes(img, [fid]), max(args.frames // 5, 1))
        print(f"  {fid:2d} {FEATURE_NAMES[fid]:47s} {r[0]:9.1f} {r[1]:9.1f} {r[2]:9.1f}")
    print(f"bf_features_us {results['paper BF-tree set (planes)'][0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(_benchmark())
