"""The numpy walk's tests: `threshold_test(fid, t)`, the test `feature fid <= t` over a whole Frame.

The test is a function (frame, rows) -> a bool when it is one value for the whole frame, else a uint8
(H, W) plane, 255 where it holds, 0 elsewhere (0 outside `rows`, a (y0, y1) band the caller needs, for
tests marked `rows_hint`). Where a feature is a non-decreasing function of an exact integer key (keys.py;
every per-pixel flight feature, with the same arithmetic as flight.py's planes), the key is compared with
the largest key whose value is <= t, found once: the decision of the float32 test bit for bit, without
the float plane. Bounds that depend only on t (and the image height) are found once; frame statistics
enter as integer offsets.
"""

from __future__ import annotations

import cv2
import numpy as np

from ssa_sim.vision.features.keys import INT_KEYS, int_bound, key_le, largest_le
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
    TAB,
    TOP_REL,
)

_U8_SOURCE = {1: ("rgb8", 0), 2: ("rgb8", 1), 3: ("rgb8", 2), 7: ("ycc8", 0), 8: ("ycc8", 1), 9: ("ycc8", 2)}
_U8_SOURCE.update({18: ("dxy8", 0), 19: ("dxy8", 1)})
_INT_KEY_PLANE = {10: "s1", 11: "q_int", 12: "q_int", 14: "uniformity_total"}


def threshold_test(fid: int, t):
    """The test `feature fid <= t` (t float32) as a function (frame, rows) -> bool or uint8 mask (above)."""
    t = np.float32(t)
    if fid > 34:
        return _flight_test(fid, t)
    if fid in _U8_SOURCE:
        attr, j = _U8_SOURCE[fid]
        b = int(np.searchsorted(TAB, t, side="right")) - 1  # TAB is increasing

        def test(frame, rows=None):
            return key_le(getattr(frame, attr)[j], b, 0, 255)

        return test
    if fid in _INT_KEY_PLANE or fid == 16:
        b, kmax = int_bound(fid, t), INT_KEYS[fid][0]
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


def _f32(k, den: float) -> np.float32:
    return np.float32(np.float64(k) / den)


def _flight_test(fid: int, t: np.float32):
    """threshold_test for features 35-70."""
    t = np.float32(t)
    if fid in PERCENTILE:
        return lambda fr, rows=None: bool(np.float32(fr.flight.percentile(PERCENTILE[fid]) / 255.0) <= t)
    if fid in OTSU_ETA:
        return lambda fr, rows=None: bool(np.float32(fr.flight.otsu_eta(OTSU_ETA[fid])[1]) <= t)
    if fid in OTSU_STRAIGHT:
        return lambda fr, rows=None: bool(fr.flight.straightness(OTSU_STRAIGHT[fid]) <= t)
    if fid in OTSU_REL or fid in TOP_REL or fid == 44 or fid == 57:
        d = largest_le(lambda k: _f32(k, 255.0), -255, 255, t)  # on c8 - ref
        if fid in OTSU_REL:
            c, ref = OTSU_REL[fid], lambda ff: ff.otsu(OTSU_REL[fid])
        elif fid in TOP_REL:
            c, ref = TOP_REL[fid], lambda ff: ff.top(TOP_REL[fid])
        elif fid == 44:
            c, ref = "y", lambda ff: ff.percentile(90)
        else:
            c, ref = "d", lambda ff: 0
        return lambda fr, rows=None: key_le(fr.flight.chan8(c), ref(fr.flight) + d, 0, 255)
    # Window sums: computed on the rows the node's pixels span (Frame.band), then compared.
    if fid in MEANS or fid in OTSU_MEANS or fid in (56, 59):
        if fid in MEANS or fid in OTSU_MEANS:
            c, k = MEANS[fid] if fid in MEANS else OTSU_MEANS[fid]
            lo, top, f = 0, k * k * 255, (lambda v: _f32(v, k * k * 255.0))
            key, rows_of = ("sum", c, k), (lambda fr: lambda a, b: fr.flight.sum_band(c, k, a, b))
        elif fid == 56:
            lo, top = 0, 81 * 81 * 255 * 255
            f = lambda v: np.float32(np.sqrt(np.float64(v) / (81.0 * 81.0 * 255.0 * 255.0)))  # noqa: E731
            key, rows_of = ("std",), (lambda fr: fr.flight.std_band)
        else:
            lo, top, f = -1089 * 255, 1089 * 255, (lambda v: _f32(v, 1089 * 255.0))
            key, rows_of = ("local",), (lambda fr: fr.flight.local_band)
        if fid in OTSU_MEANS:
            d = largest_le(f, -top, top, t)  # on S - k^2 otsu
            offset = lambda fr: k * k * fr.flight.otsu(c)  # noqa: E731
        else:
            d = largest_le(f, lo, top, t)
            offset = lambda fr: 0  # noqa: E731

        def window(fr, rows=None):
            b = d + offset(fr)
            if b < lo or b >= top:
                return b >= top
            return fr.band_le(key, rows, rows_of(fr), b)

        window.rows_hint = True
        return window
    by_h: dict[int, int] = {}  # the bounds below depend on the image height
    if fid in OTSU_ABOVE:
        c = OTSU_ABOVE[fid]

        def above(fr, rows=None):
            h = fr.h
            if h not in by_h:
                by_h[h] = largest_le(lambda v: _f32(v, float(h)), 0, h, t)
            k = by_h[h]
            if k < 0 or k >= h - 1:  # A is 0 .. h - 1
                return k >= h - 1
            return fr.flight.above_le(c, k)

        return above
    if fid in OTSU_HORIZON:
        c = OTSU_HORIZON[fid]

        def horizon(fr, rows=None):
            h = fr.h
            if h not in by_h:
                n = HORIZON_COLS * h
                by_h[h] = largest_le(lambda v: _f32(v, float(n)), -n, n, t)
            # C9(x) - 9 y <= k  <=>  9 y >= C9(x) - k
            rows9 = np.arange(0, HORIZON_COLS * h, HORIZON_COLS, dtype=np.int64)[:, None]
            return np.negative((rows9 >= (fr.flight.hcol(c) - by_h[h])[None, :]).view(np.uint8))  # 0 / 255

        return horizon
    raise KeyError(f"unknown flight feature {fid}")
