"""What each sky feature is: its number, its name and its exact recipe, the contract of both backends.

Features 1-34 are the per-pixel appearance features of de Croon et al., section 3.2; 35-70 are
frame-adaptive and larger-context features for the flying camera (issue #11). The numpy code
(frame.py, patch.py, flight.py) and the C generator (ssa_sim.vision.cgen) follow these recipes
literally, so their results agree bit for bit (IEEE float32/float64 arithmetic, no FMA contraction:
compile with `-ffp-contract=off`, no fast-math).

Features 1-34
-------------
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

Features 35-70
--------------
The paper's 34 features describe a pixel and its 5x5 patch; a grey, hazy or dim sky seen from a UAV
looks like ground to them. These add what Otsu's method has (the frame's own statistics) and wider
context, each from exact integers finished by one double operation and a float32 rounding.

Notation: c8 is one of three uint8 channels, b8 (blue), y8 (BT.601 luma, above) or cb8 (Cb);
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
  69-70 b/y_otsu_straight  how far Otsu's horizon is from a straight line, one value per frame: with c_x the
                        count of c8 > otsu(c8) in column x = 0 .. W-1 (N = W), the exact int64 sums
                        D = N Sxx - Sx^2, P = N Sxc - Sx Sc, Q = N Scc - Sc^2 give the mean squared residual
                        of the least-squares line r2 = ((double) Q - (double) P * (double) P / (double) D)
                        / ((double) N * (double) N) (0 if D = 0), and the feature f32(sqrt(max(r2, 0)) / H).
                        A UAV's horizon is a line; a street's skyline is not
"""

from __future__ import annotations

import numpy as np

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
    69: "b_otsu_straight",
    70: "y_otsu_straight",
}
FLIGHT_IDS: tuple[int, ...] = tuple(sorted(FLIGHT_NAMES))
PAPER_NAMES: dict[int, str] = dict(FEATURE_NAMES)
FEATURE_NAMES.update(FLIGHT_NAMES)
_INDEX = {name: i for i, name in FEATURE_NAMES.items()}

# Channel and window of each flight feature (the C generator reads the same tables).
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
OTSU_STRAIGHT = {69: "b", 70: "y"}
HORIZON_COLS = 9
# Features that need the RGB channels (blue, chroma): not in the DSP's YCbCr subset.
RGB_BASED = (35, 38, 51, 52, 53, 54, 57, 58, 60, 63, 66, 69)
TOP_FRACTION_DEN = 10  # top rows: max(1, H // 10)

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

TAB = np.arange(256, dtype=np.float32) / np.float32(255.0)  # uint8 value -> [0, 1], float32 division
_L = PATCH * PATCH
with np.errstate(divide="ignore", invalid="ignore"):
    _P = np.arange(_L + 1, dtype=np.float64) / float(_L)
    ENTROPY_TERM = np.where(_P > 0, -_P * np.log(np.where(_P > 0, _P, 1.0)), 0.0)  # h[c], c = 0..25


def feature_index(name: str) -> int:
    """The number (1..34: the paper's; 35..70: the flight features) of the feature called `name`."""
    try:
        return _INDEX[name]
    except KeyError:
        raise KeyError(f"unknown feature name {name!r}; known: {sorted(_INDEX)}") from None


def entropy_term(count: int) -> float:
    """h[c] = -(c/25) ln(c/25) (0 for c = 0), c = 0..25: the exact double the code uses (the table
    ENTROPY_TERM, computed with numpy's log); ports should embed these values rather than call log."""
    if not 0 <= count <= _L:
        raise ValueError(f"count must be in 0..{_L}, got {count}")
    return float(ENTROPY_TERM[count])
