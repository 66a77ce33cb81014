"""The docstring of features/spec.py is the contract a C port follows: check, bit for bit, that a scalar
transcription of each recipe (float32 via np.float32 scalars, double via Python floats) gives exactly what
the vectorised code gives, at every pixel of small random images."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from ssa_sim.vision.features.compute import compute_features
from ssa_sim.vision.features.spec import ALL_FEATURES, ENTROPY_TERM, FEATURE_NAMES, FISHER_WEIGHTS

f32 = np.float32


def tab(k: int) -> np.float32:
    return f32(k) / f32(255.0)


def reflect101(i: int, n: int) -> int:
    while i < 0 or i >= n:
        i = -i if i < 0 else 2 * (n - 1) - i
    return i


def ycc8(r: int, g: int, b: int) -> tuple[int, int, int]:
    y = (4899 * r + 9617 * g + 1868 * b + 8192) >> 14
    cr = min(max(((r - y) * 11682 + (128 << 14) + 8192) >> 14, 0), 255)
    cb = min(max(((b - y) * 9241 + (128 << 14) + 8192) >> 14, 0), 255)
    return y, cb, cr


def hsv(r: int, g: int, b: int) -> tuple[np.float32, np.float32, np.float32]:
    v, m = max(r, g, b), min(r, g, b)
    d = v - m
    s = f32(0.0) if d == 0 else f32(d) / f32(v)
    if d == 0:
        h = f32(0.0)
    else:
        if v == r:
            num = g - b
            num = num + 6 * d if num < 0 else num
        elif v == g:
            num = 2 * d + (b - r)
        else:
            num = 4 * d + (r - g)
        h = f32(num) / f32(6 * d)
    return h, s, tab(v)


def fisher(name: str, chans: dict[str, np.float32]) -> np.float32:
    names, weights, bias = FISHER_WEIGHTS[name]
    f = f32(weights[0]) * chans[names[0]]
    for c, w in zip(names[1:], weights[1:], strict=True):
        f = f + f32(w) * chans[c]
    return f + f32(bias)


def reference(rgb: np.ndarray) -> np.ndarray:
    """All 34 features by the docstring's recipes, one pixel at a time."""
    h, w = rgb.shape[:2]
    rgb = rgb.astype(int)
    y8 = np.zeros((h, w), int)
    for i in range(h):
        for j in range(w):
            y8[i, j] = ycc8(*rgb[i, j])[0]
    sorted_y = np.sort(y8.ravel())
    p75 = int(sorted_y[(3 * (h * w - 1)) // 4])
    p0 = int(sorted_y[0])
    # blue-spectrum image J
    jimg = np.zeros((h, w), np.float32)
    for i in range(h):
        for j in range(w):
            hh, ss, vv = hsv(*rgb[i, j])
            jimg[i, j] = ss if (hh > f32(0.475) and hh < f32(0.650) and vv > f32(0.15)) else f32(0.0)
    # Sobel (3x3, reflect-101) of y8
    ix = np.zeros((h, w), int)
    iy = np.zeros((h, w), int)
    for i in range(h):
        for j in range(w):
            p = [[y8[reflect101(i + a, h), reflect101(j + c, w)] for c in (-1, 0, 1)] for a in (-1, 0, 1)]
            ix[i, j] = (p[0][2] + 2 * p[1][2] + p[2][2]) - (p[0][0] + 2 * p[1][0] + p[2][0])
            iy[i, j] = (p[2][0] + 2 * p[2][1] + p[2][2]) - (p[0][0] + 2 * p[0][1] + p[0][2])
    dg_all = []
    out = np.zeros((h, w, 34), np.float32)
    for i in range(h):
        for j in range(w):
            r, g, b = (int(v) for v in rgb[i, j])
            yy, cb, cr = ycc8(r, g, b)
            hh, ss, vv = hsv(r, g, b)
            ch = {
                "r": tab(r),
                "g": tab(g),
                "b": tab(b),
                "h": hh,
                "s": ss,
                "v": vv,
                "y": tab(yy),
                "cb": tab(cb),
                "cr": tab(cr),
            }
            x = out[i, j]
            for k, n in enumerate(("r", "g", "b", "h", "s", "v", "y", "cb", "cr")):
                x[k] = ch[n]
            win = [y8[reflect101(i + a, h), reflect101(j + c, w)] for a in range(-2, 3) for c in range(-2, 3)]
            s1 = sum(win)
            s2 = sum(v * v for v in win)
            s3 = sum(v * v * v for v in win)
            var = (25 * s2 - s1 * s1) / 40640625.0
            x[9] = f32(s1 / 6375.0)
            x[10] = f32(math.sqrt(var))
            x[11] = f32(1.0 - 1.0 / (1.0 + var))
            x[12] = f32((625 * s3 - 75 * s1 * s2 + 2 * s1**3) / 259083984375.0)
            counts = [0] * 10
            for v in win:
                counts[min((10 * v) // 255, 9)] += 1
            x[13] = f32(sum(c * c for c in counts) / 625.0)
            e = 0.0
            for c in counts:  # bins in order
                e = e + float(ENTROPY_TERM[c])
            x[14] = f32(e)
            x[15] = f32(sum(abs(v - y8[i, j]) for v in win) / 6120.0)
            x[16] = f32(i) / f32(h)
            dx8 = abs(y8[i, reflect101(j - 1, w)] - y8[i, reflect101(j + 1, w)])
            dy8 = abs(y8[reflect101(i - 1, h), j] - y8[reflect101(i + 1, h), j])
            x[17], x[18] = tab(dx8), tab(dy8)
            x[19] = f32(dx8 + dy8) / f32(255.0)
            dg_all.append(dx8 + dy8)
            dbx = jimg[i, reflect101(j - 1, w)] - jimg[i, reflect101(j + 1, w)]
            dby = jimg[reflect101(i - 1, h), j] - jimg[reflect101(i + 1, h), j]
            x[21], x[22] = dbx, dby
            x[23] = abs(dbx) + abs(dby)
            x[24] = f32(yy) / f32(max(p75, 1))
            x[25] = f32(yy) / f32(max(p0, 1))
            sxx = sxy = syy = 0
            for a in (-1, 0, 1):
                for c in (-1, 0, 1):
                    ii, jj = reflect101(i + a, h), reflect101(j + c, w)
                    sxx += ix[ii, jj] * ix[ii, jj]
                    sxy += ix[ii, jj] * iy[ii, jj]
                    syy += iy[ii, jj] * iy[ii, jj]
            ca, cb_, cc = sxx / 9363600.0, sxy / 9363600.0, syy / 9363600.0
            x[26] = f32(ca * cc - cb_ * cb_ - 0.04 * (ca + cc) * (ca + cc))
            ah, chh = ca / 2, cc / 2
            x[27] = f32((ah + chh) - math.sqrt((ah - chh) * (ah - chh) + cb_ * cb_))
            half = f32(0.5)
            x[28] = (ch["cb"] - half) * (ch["cb"] - half) + (ch["cr"] - half) * (ch["cr"] - half)
            for k, n in enumerate(("fd_rgb", "fd_hsv", "fd_hs", "fd_ycbcr", "fd_cbcr")):
                x[29 + k] = fisher(n, ch)
    top = max(dg_all)
    dg = np.array(dg_all).reshape(h, w)
    out[:, :, 20] = 0 if top == 0 else dg.astype(np.float32) / f32(top)
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vectorised_code_equals_the_recipes_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 256, (7, 9, 3), dtype=np.uint8)
    if seed == 1:
        rgb = cv2.GaussianBlur(rgb, (3, 3), 1.0)
    if seed == 2:  # sky-like blues (the blue-spectrum mask is on) and ties between channels
        rgb[..., 2] = 255
        rgb[:3, :, 1] = rgb[:3, :, 0]
    got = compute_features(rgb, ALL_FEATURES)
    want = reference(rgb)
    for k in range(34):
        assert np.array_equal(got[..., k], want[..., k]), f"feature {k + 1} {FEATURE_NAMES[k + 1]}"
