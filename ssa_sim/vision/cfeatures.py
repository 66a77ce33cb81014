"""C99 code of the 34 features, following the exact recipes in ssa_sim/vision/features.py.

`plan(ids)` works out which intermediates the requested features need (YCbCr, HSV, padded grey, window
sums, ...); `render(plan, walk)` writes the complete C file: a prelude of helpers, the intermediates, one
float plane per used whole-image feature, and the per-pixel tree. The window features 14-16 are lazy
(`LAZY`): computed in 16-pixel blocks of a row only where the walk reaches a test on them. All buffers
live in one caller-owned workspace (no allocation per frame). The float32 operation order of every
feature matches the numpy code (features.py docstring is the contract), so results agree bit for bit
when compiled without FP contraction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ssa_sim.vision import cflight
from ssa_sim.vision import features as F

# Intermediates each feature needs (besides its own plane).
_NEEDS: dict[int, tuple[str, ...]] = {
    **{i: () for i in (1, 2, 3)},
    **{i: ("hsv",) for i in (4, 5, 6)},
    **{i: ("ycc",) for i in (7, 8, 9, 29, 33, 34)},
    10: ("ycc", "pad2", "s1"),
    11: ("ycc", "pad2", "s1", "s2", "q"),
    12: ("ycc", "pad2", "s1", "s2", "q"),
    13: ("ycc", "pad2", "s1", "s2", "s3"),
    14: ("ycc", "pad2", "rbins", "ru"),
    15: ("ycc", "pad2", "rbins", "re"),
    16: ("ycc", "pad2", "rtex"),
    17: (),
    **{i: ("ycc", "dxy") for i in (18, 19, 20, 21)},
    **{i: ("hsv", "blue") for i in (22, 23, 24)},
    25: ("ycc", "pct"),
    26: ("ycc", "pct"),
    27: ("ycc", "struct"),
    28: ("ycc", "struct"),
    30: (),
    31: ("hsv",),
    32: ("hsv",),
}
_ORDER = (
    "ycc",
    "hsv",
    "pad2",
    "s1",
    "s2",
    "s3",
    "q",
    "rbins",
    "ru",
    "re",
    "rtex",
    "dxy",
    "blue",
    "pct",
    "struct",
)

# Features that are a monotone non-decreasing function f(k) of an exact integer k computed in C: the tree
# compares k <= bound(t) instead of f(k) <= t (same decision, bit-exact, no float division or sqrt per
# pixel). feature: (C integer key at pixel i = y * w + x, largest k, f replicating features.py's float
# arithmetic). 14 and 16 are lazy (LAZY below): their keys are computed at pixel x of the current row.
INT_KEYS = {
    10: ("S1[i]", 25 * 255, lambda k: np.float32(k / 6375.0)),
    11: ("Q[i]", 25 * 25 * 255 * 255, lambda k: np.float32(math.sqrt(k / 40640625.0))),
    12: ("Q[i]", 25 * 25 * 255 * 255, lambda k: np.float32(1.0 - 1.0 / (1.0 + k / 40640625.0))),
    14: ("uniformity_at(COLr, x)", 625, lambda k: np.float32(k / 625.0)),
    16: ("Tr[x]", 24 * 255, lambda k: np.float32(k / 6120.0)),
    # TAB[k] of a uint8 (TAB is increasing): the uint8 itself is the key, no float plane
    **{i: (f"rgb[3 * i + {i - 1}]", 255, lambda k: F.TAB[k]) for i in (1, 2, 3)},
    **{
        i: (f"{c}[i]", 255, lambda k: F.TAB[k])
        for i, c in ((7, "y8"), (8, "cb8"), (9, "cr8"), (18, "DX8"), (19, "DY8"))
    },
}


def int_bound(fid: int, threshold: float) -> int:
    """Largest integer key k with f(k) <= threshold (f of INT_KEYS, float32 threshold); -1 if none."""
    _, kmax, f = INT_KEYS[fid]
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


def condition(p: Plan, fid: int, threshold: float) -> str:
    """C expression of the test `feature fid <= threshold` for pixel i."""
    if fid in INT_KEYS:
        return f"{INT_KEYS[fid][0]} <= {int_bound(fid, threshold)}"
    if fid in LAZY:
        return f"{LAZY[fid][1]} <= {_cf(threshold)}"
    if fid in cflight.CONSTANT:
        return f"FC{fid} <= {_cf(threshold)}"
    if fid > 34:  # an integer key against a bound found once per frame (cflight.key)
        name = p.bounds.setdefault((fid, _cf(threshold)), f"KB{len(p.bounds)}")
        return f"{cflight.row_lazy_key(cflight.key(fid)[0], p.row_lazy)} <= {name}"
    if fid in p.float_planes:
        return f"{p.plane_of[fid]}[i] <= {_cf(threshold)}"
    return f"({inline_expr(fid)}) <= {_cf(threshold)}"


_U8_SRC = {
    "r": "rgb[3 * i]",
    "g": "rgb[3 * i + 1]",
    "b": "rgb[3 * i + 2]",
    "y": "y8[i]",
    "cb": "cb8[i]",
    "cr": "cr8[i]",
}


def inline_expr(fid: int) -> str | None:
    """Feature fid at pixel i as one C float expression (the plane code's arithmetic, in its order), for the
    pointwise features that need no plane: evaluated only where a walk reaches the test (or vectorised in a
    peeled mask)."""
    if fid in (4, 5, 6):
        return f"{['Hh', 'Ss', 'Vv'][fid - 4]}[i]"
    if fid == 17:
        return "((float)y / (float)h)"
    if fid == 20:
        return "((float)(DX8[i] + DY8[i]) / 255.0f)"
    if fid == 29:
        return "((tab(cb8[i]) - 0.5f) * (tab(cb8[i]) - 0.5f) + (tab(cr8[i]) - 0.5f) * (tab(cr8[i]) - 0.5f))"
    if 30 <= fid <= 34:
        chans, weights, bias = F.FISHER_WEIGHTS[F.FEATURE_NAMES[fid]]
        src = {c: f"((float){v} / 255.0f)" for c, v in _U8_SRC.items()} | {
            "h": "Hh[i]",
            "s": "Ss[i]",
            "v": "Vv[i]",
        }
        f = f"{_cf(weights[0])} * {src[chans[0]]}"
        for c, w in zip(chans[1:], weights[1:], strict=True):
            f = f"({f} + {_cf(w)} * {src[c]})"
        return f"({f} + {_cf(bias)})"
    return None


@dataclass
class Plan:
    ids: list[int]
    needs: list[str] = field(default_factory=list)
    plane_of: dict[int, str] = field(default_factory=dict)
    float_planes: list[int] = field(default_factory=list)  # features that need a float plane
    flight: set[str] = field(default_factory=set)  # intermediates of features 35+ (cflight.py)
    bounds: dict = field(default_factory=dict)  # (feature, threshold literal) -> C name of its key bound
    row_lazy: set[str] = field(default_factory=set)  # window sums computed per row, where the walk needs them


def plan(ids: list[int], debug_planes: bool = False, planes_for: tuple[int, ...] = ()) -> Plan:
    """The intermediates of features `ids`. Window sums of features 35+ are row-lazy (computed in the walk,
    for the rows where a pixel reaches their test) unless a feature of `planes_for` (the peeled tests,
    evaluated as one vectorised mask) needs them, or with debug planes."""
    needs: set[str] = set()
    flight: set[str] = set()
    keep: set[str] = set()
    for i in ids:
        if i in _NEEDS:
            needs.update(_NEEDS[i])
        else:
            flight |= cflight.needs(i)  # KeyError for an unknown feature
            needs.add("ycc")
            if i in planes_for or debug_planes:
                keep |= cflight.needs(i)
    floats = [
        i
        for i in ids
        if i not in LAZY
        and i not in cflight.CONSTANT
        and (debug_planes or (i not in INT_KEYS and i <= 34 and inline_expr(i) is None))
    ]
    return Plan(
        ids=list(ids),
        needs=[n for n in _ORDER if n in needs],
        plane_of={i: f"F{i}" for i in ids},
        float_planes=floats,
        flight=flight,
        row_lazy={t for t in flight if cflight.is_sum(t) and t not in keep},
    )


def _cf(x: float) -> str:
    v = float(np.float32(x))
    return "0.0f" if v == 0.0 else f"{v.hex()}f"


def _cd(x: float) -> str:
    return "0.0" if x == 0.0 else float(x).hex()


PRELUDE = r"""
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#if defined(__SSE2__) && !defined(SSA_NO_SIMD)
#include <emmintrin.h>
#define SSA_SSE2 1
#else
#define SSA_SSE2 0
#endif

static inline int refl(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }
@TABDEF@/* Workspace buffers start on 64-byte boundaries. */
#define SSA_A(x) (((size_t)(x) + (size_t)63) & ~(size_t)63)

/*@ycc*/
/* OpenCV / JPEG integer RGB -> YCbCr (features.py recipe 7-9), in 16-bit lanes. With 4899 = 64*76 + 35,
   9617 = 64*150 + 17, 1868 = 64*29 + 12 the sum s = 4899 r + 9617 g + 1868 b + 8192 is 64 hi + lo with
   hi = 76 r + 150 g + 29 b <= 65025 and lo = 35 r + 17 g + 12 b + 8192 < 2^15, so
   y = s >> 14 = (hi + (lo >> 6)) >> 8 (< 2^16 throughout). Likewise, for d = r - y (or b - y) in
   [-255, 255], (d * 11682 + 8192) >> 14 = (91 d + ((34 d + 8192) >> 7)) >> 7 (11682 = 128*91 + 34) and
   (d * 9241 + 8192) >> 14 = (72 d + ((25 d + 8192) >> 7)) >> 7 (9241 = 128*72 + 25), all in int16 with
   arithmetic (floor) shifts: every value is the exact integer of the 32-bit recipe (the tests compare
   all 2^24 colours). cr = clamp(128 + that, 0, 255), cb likewise. */
static void ycc_block(const uint8_t *restrict R, const uint8_t *restrict G, const uint8_t *restrict B, int m,
                      uint8_t *restrict y8, uint8_t *restrict cb8, uint8_t *restrict cr8) {
    for (int j = 0; j < m; ++j) {
        uint16_t r = R[j], g = G[j], b = B[j];
        uint16_t hi = (uint16_t)(76 * r + 150 * g + 29 * b);
        uint16_t lo = (uint16_t)(35 * r + 17 * g + 12 * b + 8192);
        uint16_t y = (uint16_t)((uint16_t)(hi + (lo >> 6)) >> 8);
        int16_t dr = (int16_t)((int16_t)r - (int16_t)y), db = (int16_t)((int16_t)b - (int16_t)y);
        int16_t cr = (int16_t)(128 + (int16_t)((int16_t)(91 * dr + ((int16_t)(34 * dr + 8192) >> 7)) >> 7));
        int16_t cb = (int16_t)(128 + (int16_t)((int16_t)(72 * db + ((int16_t)(25 * db + 8192) >> 7)) >> 7));
        cr = cr < 0 ? 0 : (cr > 255 ? 255 : cr);
        cb = cb < 0 ? 0 : (cb > 255 ? 255 : cb);
        y8[j] = (uint8_t)y;
        cr8[j] = (uint8_t)cr;
        cb8[j] = (uint8_t)cb;
    }
}
/* RGB de-interleaving, in blocks. Plain C, and on x86-64 (whose baseline includes SSE2; no -march
   flag needed) the SSE2 byte-unpack sequence OpenCV uses (v_load_deinterleave), which compilers do not
   find by themselves. Define SSA_NO_SIMD to build the plain C path only (tested bit-exact too). */
static void deinterleave(const uint8_t *restrict p, int m, uint8_t *restrict R, uint8_t *restrict G, uint8_t *restrict B) {
    int j = 0;
#if SSA_SSE2
    for (; j + 16 <= m; j += 16) {
        const uint8_t *q = p + 3 * j;
        __m128i t00 = _mm_loadu_si128((const __m128i *)q);
        __m128i t01 = _mm_loadu_si128((const __m128i *)(q + 16));
        __m128i t02 = _mm_loadu_si128((const __m128i *)(q + 32));
        __m128i t10 = _mm_unpacklo_epi8(t00, _mm_unpackhi_epi64(t01, t01));
        __m128i t11 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t00, t00), t02);
        __m128i t12 = _mm_unpacklo_epi8(t01, _mm_unpackhi_epi64(t02, t02));
        __m128i t20 = _mm_unpacklo_epi8(t10, _mm_unpackhi_epi64(t11, t11));
        __m128i t21 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t10, t10), t12);
        __m128i t22 = _mm_unpacklo_epi8(t11, _mm_unpackhi_epi64(t12, t12));
        __m128i t30 = _mm_unpacklo_epi8(t20, _mm_unpackhi_epi64(t21, t21));
        __m128i t31 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t20, t20), t22);
        __m128i t32 = _mm_unpacklo_epi8(t21, _mm_unpackhi_epi64(t22, t22));
        _mm_storeu_si128((__m128i *)(R + j), _mm_unpacklo_epi8(t30, _mm_unpackhi_epi64(t31, t31)));
        _mm_storeu_si128((__m128i *)(G + j), _mm_unpacklo_epi8(_mm_unpackhi_epi64(t30, t30), t32));
        _mm_storeu_si128((__m128i *)(B + j), _mm_unpacklo_epi8(t31, _mm_unpackhi_epi64(t32, t32)));
    }
#endif
    for (; j < m; ++j) { R[j] = p[3 * j]; G[j] = p[3 * j + 1]; B[j] = p[3 * j + 2]; }
}
static void ycc_planes(const uint8_t *restrict rgb, int n, uint8_t *restrict y8, uint8_t *restrict cb8, uint8_t *restrict cr8) {
    enum { BLK = 256 };
    uint8_t R[BLK], G[BLK], B[BLK];
    for (int i0 = 0; i0 < n; i0 += BLK) {
        int m = n - i0 < BLK ? n - i0 : BLK;
        deinterleave(rgb + 3 * (size_t)i0, m, R, G, B);
        ycc_block(R, G, B, m, y8 + i0, cb8 + i0, cr8 + i0);
    }
}

/*@hsv*/
/* HSV from integers (recipe 4-6): H as a fraction of the circle. */
static void hsv_planes(const uint8_t *rgb, int n, float *H, float *S, float *V) {
    for (int i = 0; i < n; ++i) {
        int r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
        int v = r > g ? r : g; v = v > b ? v : b;
        int m = r < g ? r : g; m = m < b ? m : b;
        int d = v - m;
        V[i] = tab(v);
        if (d == 0) { H[i] = 0.0f; S[i] = 0.0f; continue; }
        int num;
        if (v == r) num = g - b;
        else if (v == g) num = 2 * d + (b - r);
        else num = 4 * d + (r - g);
        if (num < 0) num += 6 * d;
        H[i] = (float)num / (float)(6 * d);
        S[i] = (float)d / (float)v;
    }
}

/*@pad2*/
/* y8 padded by p pixels with reflect-101 borders. */
static void pad_u8(const uint8_t *src, int w, int h, int p, uint8_t *dst) {
    int pw = w + 2 * p;
    for (int y = -p; y < h + p; ++y) {
        const uint8_t *row = src + refl(y, h) * w;
        uint8_t *out = dst + (y + p) * pw;
        memcpy(out + p, row, (size_t)w);
        for (int x = 1; x <= p; ++x) { out[p - x] = row[refl(-x, w)]; out[p + w - 1 + x] = row[refl(w - 1 + x, w)]; }
    }
}

/*@s1*/
/* 5x5 window sums of the padded grey image raised to `power` (exact integers): running column sums
   down the rows, then 5-wide horizontal sums (both loops vectorise). `col` is pw = w + 4 int32. */
static void window_sums(const uint8_t *restrict P, int w, int h, int power, int32_t *restrict out, int32_t *restrict col) {
    int pw = w + 4;
    int32_t pv[256];
    for (int v = 0; v < 256; ++v) pv[v] = power == 1 ? v : (power == 2 ? v * v : v * v * v);
    for (int x = 0; x < pw; ++x) col[x] = 0;
    for (int k = 0; k < 4; ++k)
        for (int x = 0; x < pw; ++x) col[x] += pv[P[k * pw + x]];
    for (int y = 0; y < h; ++y) {
        const uint8_t *add = P + (y + 4) * pw;
        for (int x = 0; x < pw; ++x) col[x] += pv[add[x]];
        int32_t *o = out + y * w;
        for (int x = 0; x < w; ++x) o[x] = col[x] + col[x + 1] + col[x + 2] + col[x + 3] + col[x + 4];
        const uint8_t *sub = P + y * pw;
        for (int x = 0; x < pw; ++x) col[x] -= pv[sub[x]];
    }
}

/*@rtex*/
/* Feature 16 for the pixels x0 .. x0 + 15 (clipped to w) of row y: T = sum over the 24 neighbours of
   |y8 - y8_centre| on the padded grey image (the centre term is |c - c| = 0). The sum of one pixel stays
   in a register (max 24 * 255 = 6120) and the x loop vectorises over contiguous loads of the 5 rows. */
static void block_texture(const uint8_t *restrict P, int w, int y, int x0, uint16_t *restrict T) {
    const int pw = w + 4, m = w - x0 < 16 ? w - x0 : 16;
    const uint8_t *restrict c0 = P + (size_t)(y + 2) * (size_t)pw + 2 + x0;
    const uint8_t *restrict r[5] = {c0 - 2 * pw, c0 - pw, c0, c0 + pw, c0 + 2 * pw};
    uint16_t *restrict acc = T + x0;
    for (int x = 0; x < m; ++x) {
        const int c = c0[x];
        unsigned s = 0;
        for (int k = 0; k < 5; ++k) {
            const uint8_t *restrict q = r[k] + x;
            int d0 = q[-2] - c, d1 = q[-1] - c, d2 = q[0] - c, d3 = q[1] - c, d4 = q[2] - c;
            s += (unsigned)(d0 < 0 ? -d0 : d0) + (unsigned)(d1 < 0 ? -d1 : d1) + (unsigned)(d2 < 0 ? -d2 : d2)
               + (unsigned)(d3 < 0 ? -d3 : d3) + (unsigned)(d4 < 0 ? -d4 : d4);
        }
        acc[x] = (uint16_t)s;
    }
}

/*@rbins*/
/* Packed 10-bin histograms of 5x5 windows. OH[v] = 1 << (5 b(v)), b(v) = min((10 v) / 255, 9), so a
   window's sum of OH holds every bin count c_b (<= 25 < 32) in its own 5-bit field (... >> (5 b) & 31).
   block_cols: the 5-row column sums of row y for the windows of pixels x0 .. x0 + 15 (padded columns
   x0 .. x0 + 19, clipped); window_bins: the window of pixel x (5 column sums). */
static const uint64_t OH[256] = {@OH@};
static void block_cols(const uint8_t *restrict P, int w, int y, int x0, uint64_t *restrict col) {
    const int pw = w + 4, e = (w - x0 < 16 ? w : x0 + 16) + 4;
    const uint8_t *restrict r0 = P + (size_t)y * (size_t)pw;
    for (int x = x0; x < e; ++x)
        col[x] = OH[r0[x]] + OH[r0[x + pw]] + OH[r0[x + 2 * pw]] + OH[r0[x + 3 * pw]] + OH[r0[x + 4 * pw]];
}
static inline uint64_t window_bins(const uint64_t *col, int x) { return col[x] + col[x + 1] + col[x + 2] + col[x + 3] + col[x + 4]; }

/*@ru*/
/* Feature 14's integer key at one pixel: U = sum_b c_b^2 (<= 625); SQ2[v] = (v & 31)^2 + (v >> 5)^2
   squares two 5-bit counts at once. */
static const uint16_t SQ2[1024] = {@SQ2@};
static inline int uniformity_at(const uint64_t *col, int x) {
    uint64_t k = window_bins(col, x);
    return SQ2[k & 1023u] + SQ2[(k >> 10) & 1023u] + SQ2[(k >> 20) & 1023u] + SQ2[(k >> 30) & 1023u] + SQ2[(k >> 40) & 1023u];
}

/*@re*/
/* Feature 15 at one pixel: f32 of the double sum over bins 0..9 in order of h[c_b] (features.py). */
static const double ENT[26] = {@ENT@};
static inline float entropy_at(const uint64_t *col, int x) {
    uint64_t k = window_bins(col, x);
    double acc = 0.0;
    for (int b = 0; b < 10; ++b) acc += ENT[(k >> (5 * b)) & 31u];
    return (float)acc;
}
/*@peel*/
/* Bit b set where m[b] == j, b = 0..15; and the index of the lowest set bit: the peeled walk visits the
   pixels of one exit by their bits (no per-pixel skip branch to mispredict). */
static inline uint32_t bits16(const uint8_t *m, int j) {
#if SSA_SSE2
    return (uint32_t)_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128((const __m128i *)m), _mm_set1_epi8((char)j)));
#else
    uint32_t b = 0;
    for (int k = 0; k < 16; ++k) b |= (uint32_t)(m[k] == j) << k;
    return b;
#endif
}
static inline int lowest_bit(uint32_t v) {
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz(v);
#else
    int n = 0;
    while (!(v & 1u)) { v >>= 1; ++n; }
    return n;
#endif
}
"""

# Lazy features: computed only where some pixel's tree walk reaches a test on them (on the bench's CamVid
# frames 84 % of the pixels leave the BF tree at its root, before its texture and uniformity tests), in
# blocks of 16 pixels of one row so that the window loops still vectorise. TBLK / BBLK flag, per block
# of the current row, whether its texture / column sums are computed. feature: (statement making the
# value of pixel (x, y) available, C expression of the feature value as features.py's float32).
_BINS_READY = "if (!BBLK[x >> 4]) { block_cols(P2, w, y, x & ~15, COLr); BBLK[x >> 4] = 1; }"
LAZY: dict[int, tuple[str, str]] = {
    14: (_BINS_READY, "(float)((double)uniformity_at(COLr, x) / 625.0)"),
    15: (_BINS_READY, "entropy_at(COLr, x)"),
    16: (
        "if (!TBLK[x >> 4]) { block_texture(P2, w, y, x & ~15, Tr); TBLK[x >> 4] = 1; }",
        "(float)((double)Tr[x] / 6120.0)",
    ),
}
_LAZY_FLAGS = {14: "BBLK", 15: "BBLK", 16: "TBLK"}


@dataclass
class Peel:
    """A root-to-leaf path peeled off the per-pixel walk: every pixel of a row first gets the leaf's (sky,
    unc); `code` (a vectorised C expression at pixel i, x) is 0 for the pixels that follow the whole path
    and j for those that leave it at its j-th test; those then walk `exits[j - 1]` (the subtree on the
    other side of that test), one pass over the row per exit, so no pixel re-tests the path."""

    sky: int
    unc: str
    code: str
    exits: list[str]
    exit_lazy: list[str | None] = field(default_factory=list)  # prepare() of an exit's first test if lazy
    comment: str = ""


@dataclass
class Walk:
    """The per-pixel tree: `body` (nested ifs setting sky, unc), optionally with a path peeled off; or, when
    its root tests one value per frame, `split` = (C condition, Walk if it holds, Walk if not), decided once
    per frame (each side with its own peel)."""

    body: str = ""
    peel: Peel | None = None
    split: tuple | None = None

    def walks(self) -> list:
        return [self] if self.split is None else self.split[1].walks() + self.split[2].walks()

    def peeled(self) -> bool:
        return any(wk.peel is not None for wk in self.walks())


def prepare(p: Plan, fid: int) -> str | None:
    """C statement to run before testing feature `fid` at pixel (x, y) (lazy features), else None."""
    if fid in LAZY:
        return LAZY[fid][0]
    if fid > 34 and p.row_lazy:
        rows = sorted(t for t in cflight.needs(fid) if t in p.row_lazy)
        return " ".join(cflight.row_prepare(t) for t in rows) or None
    return None


def _prelude(need: set[str]) -> str:
    """PRELUDE with only the helper functions the plan uses (no unused-function warnings)."""
    parts = PRELUDE.split("/*@")
    out = [parts[0]]
    for part in parts[1:]:
        tag, body = part.split("*/", 1)
        if tag in need or (tag == "s1" and need & {"s1", "s2", "s3"}):
            out.append(body)
    text = "".join(out)
    oh = [1 << (5 * min((10 * v) // 255, 9)) for v in range(256)]
    text = text.replace("@OH@", ", ".join(f"0x{v:x}ull" for v in oh))
    sq2 = [(v & 31) ** 2 + (v >> 5) ** 2 for v in range(1024)]
    text = text.replace("@SQ2@", ", ".join(str(v) for v in sq2))
    return text.replace("@ENT@", ", ".join(_cd(v) for v in _entropy_table()))


def _entropy_table() -> list[float]:
    t = getattr(F, "_ENTROPY_TERM", None)
    if t is None:  # pragma: no cover
        t = [F.entropy_term(c) for c in range(26)]
    return [float(v) for v in t]


def _buffers(p: Plan, walk: Walk) -> list[tuple[str, str, str]]:
    """(C type, name, element count) of every workspace buffer the plan needs."""
    need = set(p.needs)
    names: list[tuple[str, str, str]] = []
    if "ycc" in need:
        names += [("uint8_t", "y8", "n"), ("uint8_t", "cb8", "n"), ("uint8_t", "cr8", "n")]
    if "hsv" in need:
        names += [("float", "Hh", "n"), ("float", "Ss", "n"), ("float", "Vv", "n")]
    if "pad2" in need:
        names += [("uint8_t", "P2", "(w + 4) * (h + 4)")]
    if need & {"s1", "s2", "s3"}:
        names += [("int32_t", "COL32", "w + 4")]
    for s in ("s1", "s2", "s3"):
        if s in need:
            names += [("int32_t", s.upper(), "n")]
    if "q" in need:
        names += [("int32_t", "Q", "n")]
    if "rbins" in need:
        names += [("uint64_t", "COLr", "w + 4"), ("uint8_t", "BBLK", "(w + 15) / 16")]
    if "rtex" in need:
        names += [("uint16_t", "Tr", "w"), ("uint8_t", "TBLK", "(w + 15) / 16")]
    if walk.peeled():
        names += [("uint8_t", "MASK", "w + 16")]
    if "dxy" in need:
        names += [("uint8_t", "DX8", "n"), ("uint8_t", "DY8", "n")]
    if "blue" in need:
        names += [("float", "J", "n")]
    if "struct" in need:
        names += [("int32_t", "PXX", "n"), ("int32_t", "PXY", "n"), ("int32_t", "PYY", "n")]
    names += cflight.buffers(p.flight, p.row_lazy)
    for i in p.float_planes:
        names += [("float", p.plane_of[i], "n")]
    return names


def render(p: Plan, walk: Walk | str, comment: str = "", debug_planes: bool = False) -> str:
    """The C file for the tree `walk` (a Walk, or the nested-if body alone). With `debug_planes`, a global
    `float *ssa_debug_planes` (k * n floats), when set, receives every feature plane in `p.ids` order
    (the tests compare them with features.py bit for bit)."""
    if isinstance(walk, str):
        walk = Walk(body=walk)
    L: list[str] = []
    need = set(p.needs)
    bufs = _buffers(p, walk)

    if "ycc" in need:
        L.append("    ycc_planes(rgb, n, y8, cb8, cr8);")
    if "hsv" in need:
        L.append("    hsv_planes(rgb, n, Hh, Ss, Vv);")
    if "pad2" in need:
        L.append("    pad_u8(y8, w, h, 2, P2);")
    for k, s in enumerate(("s1", "s2", "s3"), start=1):
        if s in need:
            L.append(f"    window_sums(P2, w, h, {k}, {s.upper()}, COL32);")
    if "q" in need:  # 25 S2 - S1^2 = L^2 * 255^2 * variance, exact (< 2^31)
        L.append("    for (int i = 0; i < n; ++i) Q[i] = 25 * S2[i] - S1[i] * S1[i];")
    if "dxy" in need:
        L.append(
            """    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int a = y8[y * w + refl(x - 1, w)] - y8[y * w + refl(x + 1, w)];
            int b = y8[refl(y - 1, h) * w + x] - y8[refl(y + 1, h) * w + x];
            DX8[y * w + x] = (uint8_t)(a < 0 ? -a : a);
            DY8[y * w + x] = (uint8_t)(b < 0 ? -b : b);
        }"""
        )
    if "blue" in need:
        L.append(
            f"""    for (int i = 0; i < n; ++i)
        J[i] = (Hh[i] > {_cf(F.BLUE_H_LO)} && Hh[i] < {_cf(F.BLUE_H_HI)} && Vv[i] > {_cf(F.BLUE_V_MIN)}) ? Ss[i] : 0.0f;"""
        )
    if "pct" in need:
        L.append(
            """    int p75 = 0, p0 = 0;
    {   /* lower order statistics of y8: sorted[(3 (n - 1)) / 4] and the minimum */
        long hist[256] = {0};
        for (int i = 0; i < n; ++i) hist[y8[i]]++;
        long k75 = (3L * (n - 1)) / 4, cum = 0;
        int got75 = 0, got0 = 0;
        for (int v = 0; v < 256; ++v) {
            cum += hist[v];
            if (!got0 && cum > 0) { p0 = v; got0 = 1; }
            if (!got75 && cum > k75) { p75 = v; got75 = 1; }
        }
    }"""
        )
    if "struct" in need:
        L.append(
            """    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {   /* 3x3 Sobel of y8, reflect-101 */
            int ym = refl(y - 1, h) * w, y0 = y * w, yp = refl(y + 1, h) * w;
            int xm = refl(x - 1, w), xp = refl(x + 1, w);
            int ix = (y8[ym + xp] - y8[ym + xm]) + 2 * (y8[y0 + xp] - y8[y0 + xm]) + (y8[yp + xp] - y8[yp + xm]);
            int iy = (y8[yp + xm] - y8[ym + xm]) + 2 * (y8[yp + x] - y8[ym + x]) + (y8[yp + xp] - y8[ym + xp]);
            PXX[y0 + x] = ix * ix; PXY[y0 + x] = ix * iy; PYY[y0 + x] = iy * iy;
        }"""
        )

    L += cflight.code(p.flight, p.row_lazy)
    for t in sorted(p.row_lazy):
        L.append(
            f"    int RD_{t.upper()} = 0, LAST_{t.upper()} = -2;  /* row y of {t} computed; last row computed */"
        )
    for i in p.ids:
        if i in cflight.CONSTANT:
            L.append(
                f"    const float FC{i} = {cflight.constant_expr(i)};  /* feature {i}: {F.FEATURE_NAMES[i]} */"
            )
    for (fid, thr), name in p.bounds.items():
        L.append(cflight.bound_code(name, fid, thr))

    # Whole-image feature planes.
    for i in p.float_planes:
        L.append(f"    /* feature {i}: {F.FEATURE_NAMES[i]} */")
        L.append(_plane_code(i, p.plane_of[i]))

    flags = sorted({_LAZY_FLAGS[i] for i in p.ids if i in LAZY})
    clear = "".join(f" memset({f}, 0, (size_t)((w + 15) / 16));" for f in flags)
    if debug_planes:
        for k, i in enumerate(p.ids):
            dst = f"ssa_debug_planes + (size_t){k} * (size_t)n"
            if i in LAZY:  # every pixel through the same lazy code the tree walk uses
                L.append(
                    f"    if (ssa_debug_planes) for (int y = 0; y < h; ++y) {{\n       {clear}\n"
                    f"        for (int x = 0; x < w; ++x) {{\n            {LAZY[i][0]}\n"
                    f"            ({dst})[y * w + x] = {LAZY[i][1]};\n        }}\n    }}"
                )
            elif i in cflight.CONSTANT:
                L.append(f"    if (ssa_debug_planes) for (int i = 0; i < n; ++i) ({dst})[i] = FC{i};")
            else:
                L.append(
                    f"    if (ssa_debug_planes) memcpy({dst}, {p.plane_of[i]}, sizeof(float) * (size_t)n);"
                )

    clear += "".join(f" RD_{t.upper()} = 0;" for t in sorted(p.row_lazy))
    row_start = [f"       {clear}  /* no lazy block of this row computed yet */"] if clear else []
    lines = _walk_lines(walk, row_start)
    sizes = "\n".join(f"    t += SSA_A(sizeof({c}) * (size_t)({cnt}));" for c, _, cnt in bufs)
    carve = "\n".join(
        f"    {c} *{name} = ({c} *)at; at += SSA_A(sizeof({c}) * (size_t)({cnt}));" for c, name, cnt in bufs
    )
    body = [
        f"/* {comment} */" if comment else "",
        "/* Generated by ssa_sim.vision.cexport; compile with -std=c99 -O3 -ffp-contract=off (no fast-math). */",
        _prelude(need | ({"peel"} if walk.peeled() else set())),
        cflight.helpers(p.flight, p.row_lazy) if p.flight else "",
    ]
    if debug_planes:
        body.append("float *ssa_debug_planes = NULL;")
    body.append(
        "/* Bytes of working memory ssa_segment_ws needs for a w x h image (0 if the size is invalid). */\n"
        "size_t ssa_workspace_bytes(int w, int h) {\n"
        "    if (w < 3 || h < 3) return 0;\n"
        "    const size_t n = (size_t)w * (size_t)h;\n"
        "    size_t t = 64;  /* room to align the start */\n"
        "    (void)n;\n"
        f"{sizes}\n"
        "    return t;\n"
        "}\n\n"
        "/* Segment with caller-owned working memory `ws` (ws_bytes >= ssa_workspace_bytes(w, h); any\n"
        "   alignment; one workspace per thread). No allocation. Returns 0, -2 (image below 3x3) or -3\n"
        "   (workspace too small). */\n"
        "int ssa_segment_ws(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out, void *ws, size_t ws_bytes) {\n"
        "    if (w < 3 || h < 3) return -2;\n"
        "    if (!ws || ws_bytes < ssa_workspace_bytes(w, h)) return -3;\n"
        "    const int n = w * h;\n"
        "    unsigned char *at = (unsigned char *)ws + ((64 - (size_t)((uintptr_t)ws & 63u)) & 63u);\n"
        "    (void)n; (void)at;\n"
        f"{carve}\n" + "\n".join(L) + "\n" + "\n".join(lines) + "\n    return 0;\n}\n\n"
        "/* Segment with working memory from malloc (one block per call). Returns 0, -1 if it could not be\n"
        "   allocated, -2 if the image is below 3x3. */\n"
        "int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out) {\n"
        "    size_t bytes = ssa_workspace_bytes(w, h);\n"
        "    if (bytes == 0) return -2;\n"
        "    void *ws = malloc(bytes);\n"
        "    if (!ws) return -1;\n"
        "    int rc = ssa_segment_ws(rgb, w, h, sky_out, uncert_out, ws, bytes);\n"
        "    free(ws);\n"
        "    return rc;\n"
        "}\n"
    )
    text = "\n".join(body)
    tabdef = ""
    if "tab(" in text:  # TAB[k] = (float)k / 255.0f, features.py's float32 division (a constant: thread-safe)
        tabdef = (
            "static const float TAB[256] = {"
            + ", ".join(_cf(v) for v in F.TAB)
            + "};\n#define tab(k) TAB[(k)]\n"
        )
    return text.replace("@TABDEF@", tabdef)


def _walk_lines(walk: Walk, row_start: list[str]) -> list[str]:
    """C lines of the row loop(s) of `walk`."""
    store = ["            sky_out[i] = (uint8_t)sky;", "            if (uncert_out) uncert_out[i] = unc;"]
    if walk.split is not None:
        cond, yes, no = walk.split
        return [
            f"    if ({cond}) {{  /* one value per frame: the frame walks one subtree */",
            *_walk_lines(yes, row_start),
            "    } else {",
            *_walk_lines(no, row_start),
            "    }",
        ]
    if walk.peel is None:
        lines = [
            "    for (int y = 0; y < h; ++y) {",
            *row_start,
            "        for (int x = 0; x < w; ++x) {",
            "            const int i = y * w + x;",
            "            int sky; float unc;",
            "            (void)i;",
            walk.body,
            *store,
            "        }",
            "    }",
        ]
    else:
        pe = walk.peel
        lines = [
            f"    /* {pe.comment} */",
            "    for (int y = 0; y < h; ++y) {",
            "        uint8_t *restrict so = sky_out + (size_t)y * (size_t)w;",
            f"        for (int x = 0; x < w; ++x) so[x] = {pe.sky};",
            "        if (uncert_out) {",
            "            float *restrict uo = uncert_out + (size_t)y * (size_t)w;",
            f"            for (int x = 0; x < w; ++x) uo[x] = {pe.unc};",
            "        }",
            "        for (int x = 0; x < w; ++x) {  /* where each pixel leaves the path, 0: it does not (vectorised) */",
            "            const int i = y * w + x;",
            "            (void)i;",
            f"            MASK[x] = (uint8_t)({pe.code});",
            "        }",
            "        memset(MASK + w, 0, 16);",
            *row_start,
        ]
        for j, (body_j, lazy_j) in enumerate(zip(pe.exits, pe.exit_lazy, strict=True), start=1):
            lines += [
                f"        for (int x0 = 0; x0 < w; x0 += 16) {{  /* pixels leaving at test {j}, by their bits */",
                f"            uint32_t bits = bits16(MASK + x0, {j});",
            ]
            if lazy_j:  # the subtree starts with a lazy test: its block, computed before the walk branches
                lines.append(f"            if (bits) {{ const int x = x0; {lazy_j} }}")
            lines += [
                "            while (bits) {",
                "                const int x = x0 + lowest_bit(bits);",
                "                bits &= bits - 1;",
                "                const int i = y * w + x;",
                "                int sky; float unc;",
                "                (void)i;",
                "\n".join("    " + ln for ln in body_j.split("\n")),
                *("    " + ln for ln in store),
                "            }",
                "        }",
            ]
        lines.append("    }")
    return lines


def _fisher_code(name: str, out: str) -> str:
    chans, weights, bias = F.FISHER_WEIGHTS[name]
    # (float)k / 255.0f is TAB[k] exactly; dividing (vectorised) is faster here than gathering TAB.
    src = {
        "r": "((float)rgb[3 * i] / 255.0f)",
        "g": "((float)rgb[3 * i + 1] / 255.0f)",
        "b": "((float)rgb[3 * i + 2] / 255.0f)",
        "h": "Hh[i]",
        "s": "Ss[i]",
        "v": "Vv[i]",
        "y": "((float)y8[i] / 255.0f)",
        "cb": "((float)cb8[i] / 255.0f)",
        "cr": "((float)cr8[i] / 255.0f)",
    }
    lines = ["    for (int i = 0; i < n; ++i) {", f"        float f = {_cf(weights[0])} * {src[chans[0]]};"]
    for c, w in zip(chans[1:], weights[1:], strict=True):
        lines.append(f"        f = f + {_cf(w)} * {src[c]};")
    lines.append(f"        {out}[i] = f + {_cf(bias)};")
    lines.append("    }")
    return "\n".join(lines)


def _plane_code(i: int, out: str) -> str:
    loop = "    for (int i = 0; i < n; ++i) "
    if i in (1, 2, 3):
        return f"{loop}{out}[i] = tab(rgb[3 * i + {i - 1}]);"
    if i in (4, 5, 6):
        return f"    memcpy({out}, {['Hh', 'Ss', 'Vv'][i - 4]}, sizeof(float) * (size_t)n);"
    if i in (7, 8, 9):
        return f"{loop}{out}[i] = tab({['y8', 'cb8', 'cr8'][i - 7]}[i]);"
    if i == 10:
        return f"{loop}{out}[i] = (float)((double)S1[i] / 6375.0);"
    if i in (11, 12):  # var = Q / 40640625 in double, as features.py
        expr = (
            "sqrt((double)Q[i] / 40640625.0)" if i == 11 else "1.0 - 1.0 / (1.0 + (double)Q[i] / 40640625.0)"
        )
        return f"{loop}{out}[i] = (float)({expr});"
    if i == 13:
        return (
            f"{loop}{{\n        double s1 = (double)S1[i], s2 = (double)S2[i], s3 = (double)S3[i];\n"
            f"        double num = 625.0 * s3 - 75.0 * s1 * s2 + 2.0 * (s1 * s1 * s1);\n"
            f"        {out}[i] = (float)(num / 259083984375.0);\n    }}"
        )
    if i == 17:
        return f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {out}[y * w + x] = (float)y / (float)h;"
    if i == 18:
        return f"{loop}{out}[i] = tab(DX8[i]);"
    if i == 19:
        return f"{loop}{out}[i] = tab(DY8[i]);"
    if i == 20:
        return (
            f"    {{\n        float lut[511];\n        for (int k = 0; k < 511; ++k) lut[k] = (float)k / 255.0f;\n"
            f"        {loop}{out}[i] = lut[DX8[i] + DY8[i]];\n    }}"
        )
    if i == 21:
        return (
            f"    {{\n        int top = 0;\n        for (int i = 0; i < n; ++i) {{ int g = DX8[i] + DY8[i]; if (g > top) top = g; }}\n"
            f"        float lut[511];\n        for (int k = 0; k < 511; ++k) lut[k] = top == 0 ? 0.0f : (float)k / (float)top;\n"
            f"        {loop}{out}[i] = lut[DX8[i] + DY8[i]];\n    }}"
        )
    if i in (22, 23, 24):
        ax = "J[y * w + refl(x - 1, w)] - J[y * w + refl(x + 1, w)]"
        ay = "J[refl(y - 1, h) * w + x] - J[refl(y + 1, h) * w + x]"
        expr = {22: ax, 23: ay, 24: f"fabsf({ax}) + fabsf({ay})"}[i]
        return f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {out}[y * w + x] = {expr};"
    if i in (25, 26):
        pv = "p75" if i == 25 else "p0"
        return (
            f"    {{\n        float lut[256];\n        for (int k = 0; k < 256; ++k) lut[k] = (float)k / (float)({pv} > 1 ? {pv} : 1);\n"
            f"        {loop}{out}[i] = lut[y8[i]];\n    }}"
        )
    if i in (27, 28):
        if i == 27:
            fin = "(float)(a * c - b * b - 0.04 * (a + c) * (a + c))"
        else:
            fin = "(float)((a * 0.5 + c * 0.5) - sqrt((a * 0.5 - c * 0.5) * (a * 0.5 - c * 0.5) + b * b))"
        return f"""    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {{   /* 3x3 sums of the Sobel products (reflect-101) */
            long sxx = 0, sxy = 0, syy = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {{
                    int j = refl(y + dy, h) * w + refl(x + dx, w);
                    sxx += PXX[j]; sxy += PXY[j]; syy += PYY[j];
                }}
            double a = (double)sxx / 9363600.0, b = (double)sxy / 9363600.0, c = (double)syy / 9363600.0;
            {out}[y * w + x] = {fin};
        }}"""
    if i == 29:
        return f"{loop}{{ float dcb = tab(cb8[i]) - 0.5f, dcr = tab(cr8[i]) - 0.5f; {out}[i] = dcb * dcb + dcr * dcr; }}"
    if 30 <= i <= 34:
        return _fisher_code(F.FEATURE_NAMES[i], out)
    return cflight.plane_code(i, out)
