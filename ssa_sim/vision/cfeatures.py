"""C99 code of the 34 features, following the exact recipes in ssa_sim/vision/features.py.

`plan(ids)` works out which intermediates the requested features need (YCbCr, HSV, padded grey, window
sums, ...); `render(plan, tree_body)` writes the complete C file: a prelude of helpers, the
intermediates, one float plane per used feature, and the per-pixel tree. The float32 operation order of
every feature matches the numpy code (features.py docstring is the contract), so results agree bit for
bit when compiled without FP contraction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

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
    14: ("ycc", "pad2", "bins", "u"),
    15: ("ycc", "pad2", "bins"),
    16: ("ycc", "pad2", "tsum"),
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
_ORDER = ("ycc", "hsv", "pad2", "s1", "s2", "s3", "q", "bins", "u", "tsum", "dxy", "blue", "pct", "struct")

# Features that are a monotone non-decreasing function f(k) of an exact integer k computed in C: the tree
# compares k <= bound(t) instead of f(k) <= t (same decision, bit-exact, no float division or sqrt per
# pixel). feature: (C integer plane, largest k, f replicating features.py's float arithmetic).
INT_KEYS = {
    10: ("S1", 25 * 255, lambda k: np.float32(k / 6375.0)),
    11: ("Q", 25 * 25 * 255 * 255, lambda k: np.float32(math.sqrt(k / 40640625.0))),
    12: ("Q", 25 * 25 * 255 * 255, lambda k: np.float32(1.0 - 1.0 / (1.0 + k / 40640625.0))),
    14: ("U", 625, lambda k: np.float32(k / 625.0)),
    16: ("T", 24 * 255, lambda k: np.float32(k / 6120.0)),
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
        return f"{INT_KEYS[fid][0]}[i] <= {int_bound(fid, threshold)}"
    return f"{p.plane_of[fid]}[i] <= {_cf(threshold)}"


@dataclass
class Plan:
    ids: list[int]
    needs: list[str] = field(default_factory=list)
    plane_of: dict[int, str] = field(default_factory=dict)
    float_planes: list[int] = field(default_factory=list)  # features that need a float plane


def plan(ids: list[int], debug_planes: bool = False) -> Plan:
    needs: set[str] = set()
    for i in ids:
        if i not in _NEEDS:
            raise KeyError(f"no C code for feature {i}")
        needs.update(_NEEDS[i])
    floats = [i for i in ids if debug_planes or i not in INT_KEYS]
    return Plan(ids=list(ids), needs=[n for n in _ORDER if n in needs], plane_of={i: f"F{i}" for i in ids}, float_planes=floats)


def _cf(x: float) -> str:
    v = float(np.float32(x))
    return "0.0f" if v == 0.0 else f"{v.hex()}f"


def _cd(x: float) -> str:
    return "0.0" if x == 0.0 else float(x).hex()


PRELUDE = r"""
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

static inline int refl(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }
/* TAB[k] = (float)k / 255.0f, the exact float32 division of features.py, tabulated once per call. */
static float TAB[256];
static void init_tab(void) { for (int k = 0; k < 256; ++k) TAB[k] = (float)k / 255.0f; }
#define tab(k) TAB[(k)]

/*@ycc*/
/* OpenCV / JPEG integer RGB -> YCbCr (features.py recipe 7-9). The (256 << 14) offset makes the
   shifted value non-negative, so `>> 14` is a floor division in portable C; branch-free, vectorisable. */
static void ycc_planes(const uint8_t *restrict rgb, int n, uint8_t *restrict y8, uint8_t *restrict cb8, uint8_t *restrict cr8) {
    /* In blocks: de-interleave, then the integer arithmetic on planes (vectorises). */
    enum { BLK = 256 };
    uint8_t R[BLK], G[BLK], B[BLK];
    for (int i0 = 0; i0 < n; i0 += BLK) {
        int m = n - i0 < BLK ? n - i0 : BLK;
        const uint8_t *restrict p = rgb + 3 * i0;
        for (int j = 0; j < m; ++j) { R[j] = p[3 * j]; G[j] = p[3 * j + 1]; B[j] = p[3 * j + 2]; }
        for (int j = 0; j < m; ++j) {
            int r = R[j], g = G[j], b = B[j];
            int y = (4899 * r + 9617 * g + 1868 * b + 8192) >> 14;
            int cr = (((r - y) * 11682 + (128 << 14) + 8192 + (256 << 14)) >> 14) - 256;
            int cb = (((b - y) * 9241 + (128 << 14) + 8192 + (256 << 14)) >> 14) - 256;
            cr = cr < 0 ? 0 : (cr > 255 ? 255 : cr);
            cb = cb < 0 ? 0 : (cb > 255 ? 255 : cb);
            y8[i0 + j] = (uint8_t)y;
            cr8[i0 + j] = (uint8_t)cr;
            cb8[i0 + j] = (uint8_t)cb;
        }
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
   down the rows, then 5-wide horizontal sums (both loops vectorise). */
static void window_sums(const uint8_t *restrict P, int w, int h, int power, int32_t *restrict out) {
    int pw = w + 4;
    int32_t *restrict col = (int32_t *)calloc((size_t)pw, sizeof(int32_t));
    int32_t *restrict pv = (int32_t *)malloc(sizeof(int32_t) * 256);
    if (!col || !pv) { free(col); free(pv); return; }
    for (int v = 0; v < 256; ++v) pv[v] = power == 1 ? v : (power == 2 ? v * v : v * v * v);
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
    free(col); free(pv);
}
"""


def _prelude(need: set[str]) -> str:
    """PRELUDE with only the helper functions the plan uses (no unused-function warnings)."""
    parts = PRELUDE.split("/*@")
    out = [parts[0]]
    for part in parts[1:]:
        tag, body = part.split("*/", 1)
        if tag in need or (tag == "s1" and need & {"s1", "s2", "s3"}):
            out.append(body)
    return "".join(out)


def _entropy_table() -> list[float]:
    t = getattr(F, "_ENTROPY_TERM", None)
    if t is None:  # pragma: no cover
        t = [F.entropy_term(c) for c in range(26)]
    return [float(v) for v in t]


def _alloc(lines: list[str], frees: list[str], ctype: str, name: str, count: str) -> None:
    lines.append(f"    {ctype} *{name} = ({ctype} *)malloc(sizeof({ctype}) * (size_t)({count}));")
    lines.append(f"    if (!{name}) goto fail;")
    frees.append(name)


def render(p: Plan, tree_body: str, comment: str = "", debug_planes: bool = False) -> str:
    """The C file. With `debug_planes`, a global `float *ssa_debug_planes` (k * n floats), when set,
    receives every feature plane in `p.ids` order (used by the tests to compare features bit for bit)."""
    L: list[str] = []
    frees: list[str] = []
    need = set(p.needs)
    decl = []
    # Every buffer pointer is declared NULL up front so that `goto fail` can free them all.
    names = []
    if "ycc" in need:
        names += [("uint8_t", "y8", "n"), ("uint8_t", "cb8", "n"), ("uint8_t", "cr8", "n")]
    if "hsv" in need:
        names += [("float", "Hh", "n"), ("float", "Ss", "n"), ("float", "Vv", "n")]
    if "pad2" in need:
        names += [("uint8_t", "P2", "(w + 4) * (h + 4)")]
    for s in ("s1", "s2", "s3"):
        if s in need:
            names += [("int32_t", s.upper(), "n")]
    if "q" in need:
        names += [("int32_t", "Q", "n")]
    if "bins" in need:
        names += [("uint64_t", "CNT", "n")]
    if "u" in need:
        names += [("int32_t", "U", "n")]
    if "tsum" in need:
        names += [("int32_t", "T", "n")]
    if "dxy" in need:
        names += [("uint8_t", "DX8", "n"), ("uint8_t", "DY8", "n")]
    if "blue" in need:
        names += [("float", "J", "n")]
    if "struct" in need:
        names += [("int32_t", "PXX", "n"), ("int32_t", "PXY", "n"), ("int32_t", "PYY", "n")]
    for i in p.float_planes:
        names += [("float", p.plane_of[i], "n")]
    for ctype, name, _ in names:
        decl.append(f"    {ctype} *{name} = NULL;")
    for ctype, name, count in names:
        L.append(f"    {name} = ({ctype} *)malloc(sizeof({ctype}) * (size_t)({count}));")
        L.append(f"    if (!{name}) goto fail;")
        frees.append(name)

    if "ycc" in need:
        L.append("    ycc_planes(rgb, n, y8, cb8, cr8);")
    if "hsv" in need:
        L.append("    hsv_planes(rgb, n, Hh, Ss, Vv);")
    if "pad2" in need:
        L.append("    pad_u8(y8, w, h, 2, P2);")
    for k, s in enumerate(("s1", "s2", "s3"), start=1):
        if s in need:
            L.append(f"    window_sums(P2, w, h, {k}, {s.upper()});")
    if "q" in need:  # 25 S2 - S1^2 = L^2 * 255^2 * variance, exact (< 2^31)
        L.append("    for (int i = 0; i < n; ++i) Q[i] = 25 * S2[i] - S1[i] * S1[i];")
    if "bins" in need:
        L.append(
            """    {   /* Packed bin counts: the 5x5 window sum of onehot[y8] = 1 << (5 b), b = min((10 y8) / 255, 9),
           holds all ten counts c_b (<= 25 < 32) in 5-bit fields of one uint64: CNT[i] >> (5 b) & 31. */
        int pw = w + 4;
        uint64_t onehot[256];
        for (int v = 0; v < 256; ++v) { int b = (10 * v) / 255; onehot[v] = (uint64_t)1 << (5 * (b > 9 ? 9 : b)); }
        uint64_t *restrict col = (uint64_t *)calloc((size_t)pw, sizeof(uint64_t));
        if (!col) goto fail;
        for (int k = 0; k < 4; ++k)
            for (int x = 0; x < pw; ++x) col[x] += onehot[P2[k * pw + x]];
        for (int y = 0; y < h; ++y) {
            const uint8_t *add = P2 + (y + 4) * pw, *sub = P2 + y * pw;
            for (int x = 0; x < pw; ++x) col[x] += onehot[add[x]];
            uint64_t *restrict o = CNT + (size_t)y * w;
            for (int x = 0; x < w; ++x) o[x] = col[x] + col[x + 1] + col[x + 2] + col[x + 3] + col[x + 4];
            for (int x = 0; x < pw; ++x) col[x] -= onehot[sub[x]];
        }
        free(col);
    }"""
        )
    if "u" in need:  # sum of squared bin counts (exact integers)
        L.append(
            """    for (int i = 0; i < n; ++i) {
        uint64_t k = CNT[i];
        int32_t acc = 0;
        for (int b = 0; b < 10; ++b) { int32_t c = (int32_t)((k >> (5 * b)) & 31u); acc += c * c; }
        U[i] = acc;
    }"""
        )
    if "tsum" in need:
        L.append(
            """    {   /* T = sum over the 24 neighbours of |y8_i - y8_centre| (reflect-101 padding) */
        int pw = w + 4;
        for (int y = 0; y < h; ++y) {
            const uint8_t *c0 = P2 + (y + 2) * pw + 2;
            int32_t *restrict Trow = T + y * w;
            for (int x = 0; x < w; ++x) Trow[x] = 0;
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    if (dy == 0 && dx == 0) continue;
                    const uint8_t *q = c0 + dy * pw + dx;
                    for (int x = 0; x < w; ++x) { int d = (int)q[x] - (int)c0[x]; Trow[x] += d < 0 ? -d : d; }
                }
        }
    }"""
        )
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

    # Feature planes.
    for i in p.float_planes:
        L.append(f"    /* feature {i}: {F.FEATURE_NAMES[i]} */")
        L.append(_plane_code(i, p.plane_of[i]))

    if debug_planes:
        for k, i in enumerate(p.ids):
            L.append(f"    if (ssa_debug_planes) memcpy(ssa_debug_planes + (size_t){k} * n, {p.plane_of[i]}, sizeof(float) * (size_t)n);")
    body = [
        f"/* {comment} */" if comment else "",
        "/* Generated by ssa_sim.vision.cexport; compile with -std=c99 -O2 -ffp-contract=off. */",
        _prelude(need),
    ]
    if debug_planes:
        body.append("float *ssa_debug_planes = NULL;")
    if any(i in (15,) for i in p.ids):
        ent = ", ".join(_cd(v) for v in _entropy_table())
        body.append(f"static const double ENT[26] = {{{ent}}};")
    body.append(
        "int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out) {\n"
        "    const int n = w * h;\n"
        "    int rc = -1;\n"
        "    if (w < 3 || h < 3) return -2;\n"
        "    init_tab();\n"
        + "\n".join(decl)
        + "\n"
        + "\n".join(L)
        + "\n    for (int i = 0; i < n; ++i) {\n        int sky; float unc;\n"
        + tree_body
        + "\n        sky_out[i] = (uint8_t)sky;\n        if (uncert_out) uncert_out[i] = unc;\n    }\n"
        "    rc = 0;\nfail:\n"
        + "\n".join(f"    free({f});" for f in frees)
        + "\n    return rc;\n}\n"
    )
    return "\n".join(body)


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
        expr = "sqrt((double)Q[i] / 40640625.0)" if i == 11 else "1.0 - 1.0 / (1.0 + (double)Q[i] / 40640625.0)"
        return f"{loop}{out}[i] = (float)({expr});"
    if i == 13:
        return (
            f"{loop}{{\n        double s1 = (double)S1[i], s2 = (double)S2[i], s3 = (double)S3[i];\n"
            f"        double num = 625.0 * s3 - 75.0 * s1 * s2 + 2.0 * (s1 * s1 * s1);\n"
            f"        {out}[i] = (float)(num / 259083984375.0);\n    }}"
        )
    if i == 14:
        return f"{loop}{out}[i] = (float)((double)U[i] / 625.0);"
    if i == 15:  # double sum in bin order 0..9, as features.py
        return (
            f"{loop}{{\n        double acc = 0.0;\n"
            f"        for (int b = 0; b < 10; ++b) acc += ENT[(CNT[i] >> (5 * b)) & 31u];\n"
            f"        {out}[i] = (float)acc;\n    }}"
        )
    if i == 16:
        return f"{loop}{out}[i] = (float)((double)T[i] / 6120.0);"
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
    raise KeyError(i)
