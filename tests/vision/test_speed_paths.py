"""The fast paths equal the reference recipes bit for bit (session 9 speed work, issue #11).

numpy backend: Segmenter.segment walks the tree over whole-frame masks with integer-key tests
(features.threshold_test); Segmenter.segment_reference is the float feature stack and the sklearn walk.
C export: the peeled leaf path and uint8 keys. Each is compared on real frames, random frames, odd sizes
and flat frames, for the shipped trees and for random trees over every feature.
"""

import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim.vision.features.compute import compute_features, grey8
from ssa_sim.vision.features.flight import hist8, otsu, otsu_many
from ssa_sim.vision.features.frame import Frame
from ssa_sim.vision.features.thresholds import threshold_test
from ssa_sim.vision.segmenter import MODEL_NAMES, Segmenter, load_segmenter
from ssa_sim.vision.trees.model_file import tree_from_dict

SKY = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "sky"
HAS_CC = shutil.which("cc") is not None or shutil.which("gcc") is not None
ALL = list(range(1, 71))


def _frames():
    out = []
    files = []
    for pattern in ("camvid/test", "horizon_uav/val", "labelme_facade/test", "ade20k_sky/val"):
        files += sorted(SKY.glob(f"{pattern}/images/*.jpg"))[::47][:3]
    for f in files:
        rgb = cv2.cvtColor(cv2.imread(str(f)), cv2.COLOR_BGR2RGB)
        out.append(np.ascontiguousarray(cv2.resize(rgb, (160, 120), interpolation=cv2.INTER_AREA)))
    if files:
        rgb = cv2.cvtColor(cv2.imread(str(files[0])), cv2.COLOR_BGR2RGB)
        out.append(np.ascontiguousarray(rgb))  # as stored
        out.append(np.ascontiguousarray(cv2.resize(rgb, (77, 41), interpolation=cv2.INTER_AREA)))
    rng = np.random.default_rng(9)
    out.append(rng.integers(0, 256, (37, 53, 3), dtype=np.uint8))
    out.append(cv2.GaussianBlur(rng.integers(0, 256, (120, 160, 3), dtype=np.uint8), (9, 9), 3.0))
    out.append(rng.integers(0, 256, (3, 3, 3), dtype=np.uint8))
    out.append(rng.integers(0, 256, (5, 200, 3), dtype=np.uint8))
    out.append(rng.integers(0, 256, (150, 4, 3), dtype=np.uint8))
    for v in (0, 128, 255):
        out.append(np.full((8, 9, 3), v, np.uint8))
    sky = np.zeros((60, 80, 3), np.uint8)
    sky[:25] = (150, 180, 235)
    sky[25:] = (60, 80, 40)
    sky[25:, ::7] = (90, 100, 60)
    out.append(sky)
    return out


FRAMES = _frames()


def _same(a, b):
    (sa, ua), (sb, ub) = a, b
    return (
        sa.dtype == sb.dtype == bool
        and ua.dtype == ub.dtype == np.float32
        and np.array_equal(sa, sb)
        and np.array_equal(ua.view(np.uint32), ub.view(np.uint32))
    )


def _random_tree(ids, frame, rng, depth=7):
    """A random full tree over `ids`, thresholds at feature values of `frame` (ties at `<=`)."""
    planes = compute_features(frame, ids).reshape(-1, len(ids))
    nodes = []

    def grow(d):
        me = len(nodes)
        nodes.append(None)
        if d == 0 or (d < depth and rng.random() < 0.15):  # never a leaf at the root
            nodes[me] = {"counts": [int(rng.integers(0, 50)), int(rng.integers(1, 50))]}
            return me
        j = int(rng.integers(len(ids)))
        col = planes[:, j]
        thr = float(col[rng.integers(col.size)]) if rng.random() < 0.8 else float(rng.normal(0.0, 2.0))
        left = grow(d - 1)
        right = grow(d - 1)
        nodes[me] = {"feature": ids[j], "threshold": thr, "left": left, "right": right, "counts": [1, 1]}
        return me

    grow(depth)
    return tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": list(ids),
            "feature_sigma": [0.1] * len(ids),
            "nodes": nodes,
        }
    )


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_shipped_trees_fast_walk_equals_reference(name):
    seg = load_segmenter(name)
    assert seg._walk is not None and seg._walk.ok
    for m in sorted({seg.m, 0.0, 0.5, -0.5}):
        s = seg.with_shift(m)
        for img in FRAMES:
            assert _same(s.segment(img), s.segment_reference(img)), (name, m, img.shape)


@pytest.mark.parametrize("seed", range(6))
def test_random_trees_fast_walk_equals_reference(seed):
    rng = np.random.default_rng(seed)
    ids = sorted(rng.choice(ALL, size=12, replace=False).tolist()) if seed else ALL
    ref = FRAMES[seed % len(FRAMES)] if FRAMES[seed % len(FRAMES)].shape[0] >= 3 else FRAMES[0]
    seg = Segmenter(_random_tree(ids, ref, rng))
    for img in FRAMES:
        assert _same(seg.segment(img), seg.segment_reference(img)), (seed, img.shape)


def test_every_threshold_test_equals_the_float_test():
    rng = np.random.default_rng(3)
    for img in FRAMES[::2]:
        h = img.shape[0]
        planes = compute_features(img, ALL)
        for j, fid in enumerate(ALL):
            col = planes[:, :, j]
            cands = [col.min(), col.max(), np.median(col), *rng.choice(col.ravel(), 3)]
            cands += [
                np.nextafter(np.float32(col.min()), np.float32(-np.inf)),
                np.float32(-1e30),
                np.float32(1e30),
            ]
            for thr in np.asarray(cands, np.float32):
                test = threshold_test(fid, thr)
                fr = Frame(img)
                want = col <= thr
                got = test(fr, None)
                if isinstance(got, bool):  # decided for the whole frame
                    assert (want == got).all(), (fid, float(thr), img.shape)
                else:
                    assert isinstance(got, np.ndarray) and got.dtype == np.uint8 and got.shape == want.shape
                    assert set(np.unique(got).tolist()) <= {0, 255}, fid
                    assert np.array_equal(got == 255, want), (fid, float(thr), img.shape)
                if getattr(test, "rows_hint", False) and h > 2:  # a band: right inside it, 0 outside
                    y0, y1 = sorted(rng.integers(0, h + 1, 2).tolist())
                    got = test(Frame(img), (y0, y1))
                    if not isinstance(got, bool):
                        assert np.array_equal(got[y0:y1] == 255, want[y0:y1]), (fid, y0, y1)
                        assert not got[:y0].any() and not got[y1:].any()


def test_bands_extend_and_equal_the_full_planes():
    img = FRAMES[0]
    fr = Frame(img)
    full = fr.texture_sum()
    h = img.shape[0]
    for y0, y1 in ((10, 20), (5, 25), (0, 3), (h - 4, h), (0, h), (7, 8)):
        assert np.array_equal(fr.texture_rows(y0, y1), full[y0:y1])
        assert np.array_equal(fr.uniformity_band(y0, y1), fr.uniformity_total[y0:y1])
    for small in [f for f in FRAMES if f.shape[:2] in ((3, 3), (5, 200))]:  # every band
        fs = Frame(small)
        for y0 in range(small.shape[0]):
            for y1 in range(y0 + 1, small.shape[0] + 1):
                assert np.array_equal(fs.uniformity_band(y0, y1), fs.uniformity_total[y0:y1])
                assert np.array_equal(fs.texture_band(y0, y1), fs.texture_sum()[y0:y1])
    ff = fr.flight
    for c, k in (("cb", 9), ("y", 33), ("b", 17)):
        ref = ff.sum(c, k)
        for y0, y1 in ((0, h), (3, 9), (h - 2, h), (0, 1)):
            assert np.array_equal(ff.sum_band(c, k, y0, y1), ref[y0:y1])
    assert np.array_equal(ff.std_band(2, h - 1), ff.std_key()[2 : h - 1])
    assert np.array_equal(ff.local_band(0, h), ff.local_key())


def test_otsu_many_equals_otsu():
    rng = np.random.default_rng(5)
    hists = []
    for i in range(3000):
        h = np.zeros(256, np.int64)
        kind = i % 5
        if kind == 0:
            h[rng.integers(0, 256)] = rng.integers(1, 1000)
        elif kind == 1:
            h[rng.integers(0, 256, 2)] = rng.integers(1, 1000, 2)
        elif kind == 2:
            h = rng.integers(0, 50, 256)
        elif kind == 3:
            lo, hi = sorted(rng.integers(0, 256, 2))
            h[lo : hi + 1] = rng.integers(0, 3000, hi - lo + 1)
        else:
            h[rng.integers(0, 256, rng.integers(1, 10))] = rng.integers(0, 100000)
        hists.append(h)
    hists.append(np.zeros(256, np.int64))
    got = otsu_many(np.stack(hists))
    for h, (t, eta) in zip(hists, got, strict=True):
        t0, eta0 = otsu(h)
        assert t == t0 and np.float64(eta).view(np.uint64) == np.float64(eta0).view(np.uint64)


def test_otsu_matches_the_session_8_recipe():
    """otsu() was rewritten to fewer array calls; this is the earlier code, verbatim."""

    def old(hist):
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

    rng = np.random.default_rng(6)
    for img in FRAMES:
        for c8 in (grey8(img), cv2.split(img)[2]):
            h = hist8(c8)
            assert otsu(h) == old(h)
    for _ in range(2000):
        h = rng.integers(0, 40, 256) * (rng.random(256) < rng.random())
        if h.sum() == 0:
            h[rng.integers(256)] = 3
        a, b = otsu(h), old(h)
        assert a[0] == b[0] and np.float64(a[1]).view(np.uint64) == np.float64(b[1]).view(np.uint64)


WINDOWS = [*range(45, 57), 58, 59, 60, 61, 62, 63, 66]  # row-lazy window sums in C, peeled column features


@pytest.mark.skipif(not HAS_CC, reason="no C compiler")
@pytest.mark.parametrize("seed", [11, 12, 13, 14, 15])
def test_random_trees_in_c_equal_numpy(seed, tmp_path):
    from ssa_sim.vision.cgen.csegmenter import CSegmenter
    from ssa_sim.vision.cgen.export import _peel_path

    rng = np.random.default_rng(seed)
    pool = WINDOWS if seed >= 14 else ALL
    ids = sorted(rng.choice(pool, size=min(14, len(pool)), replace=False).tolist())
    tree = _random_tree(ids, FRAMES[0], rng, depth=8)
    seg = Segmenter(tree)
    print(seed, "peeled path", _peel_path(tree))
    c = CSegmenter.build(tree, f"random{seed}", out_dir=tmp_path, native=seed % 2 == 0)
    for img in FRAMES:
        if min(img.shape[:2]) < 3:
            continue
        assert _same(seg.segment(img), c.segment(img)), (seed, img.shape)
        assert _same(seg.segment_reference(img), c.segment(img)), (seed, img.shape)


def test_peel_path_is_the_heaviest_leaf_behind_non_lazy_tests():
    from ssa_sim.vision.cgen.export import _peel_path, generate_c

    def leaf(a, b):
        return {"counts": [a, b]}

    nodes = [
        {"feature": 61, "threshold": 0.0, "left": 1, "right": 4, "counts": [1, 1]},
        {"feature": 16, "threshold": 0.05, "left": 2, "right": 3, "counts": [1, 1]},
        leaf(0, 900),  # heaviest, but behind the lazy texture test
        leaf(10, 10),
        {"feature": 62, "threshold": 0.0, "left": 5, "right": 6, "counts": [1, 1]},
        leaf(30, 40),
        leaf(500, 5),
    ]
    tree = tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": [16, 61, 62],
            "feature_sigma": [0.1] * 3,
            "nodes": nodes,
        }
    )
    assert _peel_path(tree) == [(0, False), (4, False), (6, True)]
    assert "peeled leaf 6 (2 tests)" in generate_c(tree)
    seg = Segmenter(tree)
    for img in FRAMES:
        assert _same(seg.segment(img), seg.segment_reference(img))


@pytest.mark.skipif(not HAS_CC, reason="no C compiler")
def test_frame_level_tests_split_the_c_walk(tmp_path):
    """Tests on one value per frame (gated trees) at the top: decided once per frame in C and numpy."""
    from ssa_sim.vision.cgen.csegmenter import CSegmenter
    from ssa_sim.vision.cgen.export import generate_c

    rng = np.random.default_rng(21)
    frame_ids = [41, 42, 43, 63, 64, 65]
    vals = {i: compute_features(img, [i])[0, 0, 0] for img in FRAMES[:4] for i in frame_ids}
    sub = [_random_tree([8, 9, 16, 36, 61, 62, 48], FRAMES[k], rng, depth=5) for k in range(3)]

    def nodes_of(tree, base):
        t = tree.tree_
        out = []
        for k in range(t.n_nodes):
            if t.feature[k] < 0:
                out.append({"counts": t.counts[k].tolist()})
            else:
                fid = int(tree.feature_ids_[t.feature[k]])
                out.append(
                    {
                        "feature": fid,
                        "threshold": float(t.threshold[k]),
                        "left": int(t.left[k]) + base,
                        "right": int(t.right[k]) + base,
                        "counts": [1, 1],
                    }
                )
        return out

    # root: f64 <= v; left: f41 <= v (two subtrees), right: one subtree
    nodes = [
        {"feature": 64, "threshold": float(vals[64]), "left": 1, "right": 0, "counts": [1, 1]},
        {"feature": 41, "threshold": float(vals[41]), "left": 0, "right": 0, "counts": [1, 1]},
    ]
    for j, tr in enumerate(sub):
        base = len(nodes)
        nodes += nodes_of(tr, base)
        if j == 0:
            nodes[1]["left"] = base
        elif j == 1:
            nodes[1]["right"] = base
        else:
            nodes[0]["right"] = base
    ids = [8, 9, 16, 36, 41, 48, 61, 62, 64]
    tree = tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": ids,
            "feature_sigma": [0.1] * len(ids),
            "nodes": nodes,
        }
    )
    assert generate_c(tree).count("one value per frame") == 2
    seg = Segmenter(tree)
    c = CSegmenter.build(tree, "gated", out_dir=tmp_path)
    for img in FRAMES:
        if min(img.shape[:2]) < 3:
            continue
        assert _same(seg.segment(img), seg.segment_reference(img)), img.shape
        assert _same(seg.segment(img), c.segment(img)), img.shape


@pytest.mark.skipif(not HAS_CC, reason="no C compiler")
def test_segment_into_reused_outputs(tmp_path):
    """The call that reuses the previous outputs (cached addresses) writes what a fresh call writes."""
    from ssa_sim.vision.cgen.csegmenter import CSegmenter

    seg = load_segmenter("bf_tree")
    c = CSegmenter.build(seg.tree, "bf", m=seg.m, out_dir=tmp_path)
    big = [f for f in FRAMES if f.shape[:2] == (120, 160)][:3]
    sky, unc = np.empty((120, 160), np.uint8), np.empty((120, 160), np.float32)
    for img in big + [FRAMES[-1]] + big:
        if img.shape[:2] != (120, 160):
            s2, u2 = np.empty(img.shape[:2], np.uint8), np.empty(img.shape[:2], np.float32)
            c.segment_into(img, s2, u2)
            assert _same((s2.view(bool), u2), seg.segment(img))
            with pytest.raises(ValueError):
                c.segment_into(img, sky, unc)  # wrong size for these outputs
            continue
        c.segment_into(img, sky, unc)
        assert _same((sky.view(bool), unc), seg.segment(img))
    sky.flags.writeable = False
    with pytest.raises(ValueError):
        c.segment_into(big[0], sky, unc)
