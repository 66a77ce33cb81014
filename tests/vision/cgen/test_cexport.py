"""Generated C (tree + features) agrees with the Python segmenter pixel for pixel."""

import ctypes
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim.vision.cgen.compile import compile_shared
from ssa_sim.vision.cgen.csegmenter import CSegmenter
from ssa_sim.vision.cgen.export import generate_c
from ssa_sim.vision.features.compute import compute_features
from ssa_sim.vision.features.spec import FEATURE_NAMES, TAB
from ssa_sim.vision.segmenter import Segmenter
from ssa_sim.vision.trees.model_file import tree_from_dict

pytestmark = pytest.mark.skipif(
    shutil.which("cc") is None and shutil.which("gcc") is None, reason="no C compiler"
)

SKY = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "sky"


def _images():
    """A few real photographs (original size and 160x120) plus synthetic frames."""
    out = []
    files = sorted(SKY.glob("*/*/images/*.jpg"))[::90][:5] if SKY.is_dir() else []
    for f in files:
        rgb = cv2.cvtColor(cv2.imread(str(f)), cv2.COLOR_BGR2RGB)
        out.append(np.ascontiguousarray(rgb))
        out.append(np.ascontiguousarray(cv2.resize(rgb, (160, 120), interpolation=cv2.INTER_AREA)))
    rng = np.random.default_rng(0)
    out.append(rng.integers(0, 256, (37, 53, 3), dtype=np.uint8))  # odd sizes, noise
    grad = np.zeros((120, 160, 3), np.uint8)
    grad[..., 2] = np.linspace(255, 0, 120, dtype=np.uint8)[:, None]
    grad[60:, :, :2] = 90
    out.append(grad)
    out.append(np.full((8, 9, 3), 128, np.uint8))  # flat grey: zero gradients, zero max
    return out


IMAGES = _images()


def _chain_tree(ids, thresholds):
    """A chain testing every feature in turn (right branch continues); leaves have distinct counts."""
    nodes = []
    for k, (i, t) in enumerate(zip(ids, thresholds, strict=True)):
        me = len(nodes)
        nodes.append({"feature": i, "threshold": float(t), "left": me + 1, "right": me + 2, "counts": [1, 1]})
        nodes.append({"counts": [k % 3, 1 + k]})
    nodes.append({"counts": [7, 2]})
    return tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": list(ids),
            "feature_sigma": [1.0] * len(ids),
            "nodes": nodes,
        }
    )


@pytest.fixture(scope="module", params=["portable", "native", "plain-c"])
def chain_lib(request, tmp_path_factory):
    ids = list(range(1, 35))
    ref = IMAGES[1] if len(IMAGES) > 3 else IMAGES[-2]
    feats = compute_features(ref, ids).reshape(-1, 34)
    # Thresholds that are feature values (ties at `<=` make any rounding difference visible).
    thr = [float(np.quantile(feats[:, k], 0.6, method="lower")) for k in range(34)]
    tree = _chain_tree(ids, thr)
    src = generate_c(tree, "chain", debug_planes=True)
    flags = ("-DSSA_NO_SIMD",) if request.param == "plain-c" else ()
    lib = compile_shared(
        src, tmp_path_factory.mktemp("cseg"), native=request.param == "native", extra_flags=flags
    )
    return tree, lib, ids


def test_every_feature_is_bit_exact(chain_lib):
    tree, lib_path, ids = chain_lib
    lib = ctypes.CDLL(str(lib_path))
    fn = lib.ssa_segment
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    dbg = ctypes.c_void_p.in_dll(lib, "ssa_debug_planes")
    for img in IMAGES:
        h, w = img.shape[:2]
        planes = np.zeros((34, h, w), np.float32)
        dbg.value = planes.ctypes.data
        sky = np.zeros((h, w), np.uint8)
        unc = np.zeros((h, w), np.float32)
        assert fn(img.ctypes.data, w, h, sky.ctypes.data, unc.ctypes.data) == 0
        py = compute_features(img, ids)
        for k, i in enumerate(ids):
            diff = planes[k].view(np.uint32) != np.ascontiguousarray(py[:, :, k]).view(np.uint32)
            assert not diff.any(), (
                f"feature {i} ({FEATURE_NAMES[i]}) differs at {diff.sum()} pixels of {img.shape}"
            )
    dbg.value = None


def test_chain_tree_segmentation_agrees(chain_lib):
    tree, lib_path, _ = chain_lib
    cseg = CSegmenter(lib_path)
    pseg = Segmenter(tree)
    n_sky = 0
    for img in IMAGES:
        ps, pu = pseg.segment(img)
        cs, cu = cseg.segment(img)
        assert np.array_equal(ps, cs)
        assert np.array_equal(pu.view(np.uint32), cu.view(np.uint32))
        n_sky += int(ps.sum())
    assert n_sky > 0  # the test exercises both classes


@pytest.mark.parametrize(
    ("name", "native"),
    [
        ("bf_tree", False),
        ("bf_tree", True),
        ("full_tree", True),
        ("hsv_tree", False),
        ("tree_without_y", False),
    ],
)
def test_shipped_tree_agrees(name, native, tmp_path):
    from ssa_sim.vision.segmenter import load_segmenter

    seg = load_segmenter(name)  # the models ship: a missing one must fail, not skip
    for m in sorted({0.0, 0.5, seg.m}):  # seg.m: the shipped operating point (what the bench runs)
        s = seg.with_shift(m)
        cseg = CSegmenter.build(s.tree, name, m=m, out_dir=tmp_path, native=native)
        for img in IMAGES:
            ps, pu = s.segment(img)
            cs, cu = cseg.segment(img)
            assert np.array_equal(ps, cs), f"{name} m={m} {img.shape}: {(ps != cs).sum()} pixels differ"
            assert np.array_equal(pu, cu)


def test_missing_compiler_is_a_clear_error(monkeypatch):
    import ssa_sim.vision.cgen.compile as cx
    from ssa_sim.errors import InputError

    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(cx.shutil, "which", lambda name: None)
    with pytest.raises(InputError, match="no C compiler found"):
        cx.compile_shared("int x;")


# --- code paths of the fast C (workspace, lazy blocks, peeled root, 16-bit YCbCr, plain-C build) -----
def _tree(nodes, ids):
    return tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": list(ids),
            "feature_sigma": [1.0] * len(ids),
            "nodes": nodes,
        }
    )


def _noise_images():
    """Random images of sizes around the 16-pixel blocks and the 3x3 minimum (all borders), smoothed
    ones so that window features take many values."""
    rng = np.random.default_rng(7)
    out = []
    for h, w in ((3, 3), (4, 17), (5, 16), (19, 33), (40, 31), (120, 160)):
        img = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        out.append(img)
        out.append(np.ascontiguousarray(cv2.GaussianBlur(img, (5, 5), 1.5)))
    return out


@pytest.fixture(scope="module", params=[False, True], ids=["sse2", "plain-c"])
def window_lib(request, tmp_path_factory):
    """Debug-plane build of a tree testing the lazy window features 14, 15, 16 (and YCbCr 7-9)."""
    # a chain: pixels with Y, Cb, Cr above 0.3 go on to the texture, uniformity and entropy tests
    tree = _chain_tree([7, 8, 9, 16, 14, 15], [0.3, 0.3, 0.3, 0.05, 0.3, 1.2])
    ids = [7, 8, 9, 14, 15, 16]  # debug-plane order: sorted feature ids
    flags = ("-DSSA_NO_SIMD",) if request.param else ()
    lib = compile_shared(
        generate_c(tree, "win", debug_planes=True), tmp_path_factory.mktemp("cwin"), extra_flags=flags
    )
    return tree, lib, ids


def _debug_planes(lib_path, img, k):
    lib = ctypes.CDLL(str(lib_path))
    fn = lib.ssa_segment
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    dbg = ctypes.c_void_p.in_dll(lib, "ssa_debug_planes")
    h, w = img.shape[:2]
    planes = np.zeros((k, h, w), np.float32)
    sky = np.zeros((h, w), np.uint8)
    dbg.value = planes.ctypes.data
    try:
        assert fn(np.ascontiguousarray(img).ctypes.data, w, h, sky.ctypes.data, None) == 0
    finally:
        dbg.value = None
    return planes


def test_lazy_window_features_equal_the_direct_ones_on_random_images(window_lib):
    """Blockwise lazy bin counts / texture (every pixel, borders included) equal the numpy box filters."""
    tree, lib_path, ids = window_lib
    cseg, pseg = CSegmenter(lib_path), Segmenter(tree)
    for img in _noise_images():
        planes = _debug_planes(lib_path, img, len(ids))
        py = compute_features(img, ids)
        for k, i in enumerate(ids):
            diff = planes[k].view(np.uint32) != np.ascontiguousarray(py[:, :, k]).view(np.uint32)
            assert not diff.any(), f"feature {i} differs at {diff.sum()} pixels of {img.shape}"
        ps, pu = pseg.segment(img)
        cs, cu = cseg.segment(img)  # the walk computes the blocks only where its tests need them
        assert np.array_equal(ps, cs) and np.array_equal(pu.view(np.uint32), cu.view(np.uint32)), img.shape


@pytest.mark.parametrize("plain_c", [False, True], ids=["sse2", "plain-c"])
def test_ycbcr_is_exact_for_all_2_24_colours(plain_c, tmp_path):
    """The 16-bit YCbCr (and the SSE2 / plain-C de-interleaving) against the 32-bit integer recipe."""
    tree = _chain_tree([7, 8, 9], [0.5, 0.5, 0.5])
    flags = ("-DSSA_NO_SIMD",) if plain_c else ()
    lib_path = compile_shared(generate_c(tree, "ycc", debug_planes=True), tmp_path, extra_flags=flags)
    lut = TAB
    for g0 in range(0, 256, 64):  # 4 images of 2048 x 2048: 64 green levels x all red x all blue each
        r, g, b = np.meshgrid(np.arange(256), np.arange(g0, g0 + 64), np.arange(256), indexing="ij")
        img = np.stack([r, g, b], axis=-1).astype(np.uint8).reshape(2048, 2048, 3)
        planes = _debug_planes(lib_path, img, 3)
        r8, g8, b8 = (img[..., c].astype(np.int64) for c in range(3))
        y = (4899 * r8 + 9617 * g8 + 1868 * b8 + 8192) >> 14
        cr = np.clip(((r8 - y) * 11682 + (128 << 14) + 8192) >> 14, 0, 255)
        cb = np.clip(((b8 - y) * 9241 + (128 << 14) + 8192) >> 14, 0, 255)
        for k, ref in enumerate((y, cb, cr)):
            assert np.array_equal(planes[k], lut[ref]), f"channel {k} differs for green {g0}..{g0 + 63}"


@pytest.mark.parametrize(
    "shape",
    ["root-two-subtrees", "root-lazy", "leaf-right", "single-leaf"],
)
def test_tree_shapes_agree(shape, tmp_path):
    """The peeled root (leaf on either side), no peel (two subtrees, or a lazy feature at the root), a
    one-leaf tree; through ssa_segment_ws, ssa_segment and without an uncertainty output."""
    ids = [16, 33, 14]
    if shape == "root-two-subtrees":
        nodes = [
            {"feature": 33, "threshold": 1.2, "left": 1, "right": 4, "counts": [1, 1]},
            {"feature": 16, "threshold": 0.03, "left": 2, "right": 3, "counts": [1, 1]},
            {"counts": [1, 3]},
            {"counts": [4, 1]},
            {"feature": 14, "threshold": 0.35, "left": 5, "right": 6, "counts": [1, 1]},
            {"counts": [2, 5]},
            {"counts": [6, 1]},
        ]
    elif shape == "root-lazy":
        nodes = [
            {"feature": 16, "threshold": 0.03, "left": 1, "right": 2, "counts": [1, 1]},
            {"counts": [1, 3]},
            {"feature": 33, "threshold": 2.0, "left": 3, "right": 4, "counts": [1, 1]},
            {"counts": [4, 1]},
            {"counts": [2, 7]},
        ]
    elif shape == "leaf-right":
        nodes = [
            {"feature": 33, "threshold": 1.5, "left": 1, "right": 4, "counts": [1, 1]},
            {"feature": 14, "threshold": 0.3, "left": 2, "right": 3, "counts": [1, 1]},
            {"counts": [1, 3]},
            {"counts": [4, 1]},
            {"counts": [2, 9]},
        ]
    else:
        nodes = [{"counts": [3, 8]}]
        ids = [33]
    tree = _tree(nodes, ids)
    pseg = Segmenter(tree)
    cseg = CSegmenter.build(tree, shape, out_dir=tmp_path)
    lib = ctypes.CDLL(str(cseg.lib_path))
    plain = lib.ssa_segment
    plain.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    n_sky = 0
    for img in IMAGES + _noise_images():
        ps, pu = pseg.segment(img)
        cs, cu = cseg.segment(img)
        assert np.array_equal(ps, cs), f"{shape} {img.shape}: {(ps != cs).sum()} pixels differ"
        assert np.array_equal(pu.view(np.uint32), cu.view(np.uint32))
        h, w = img.shape[:2]
        sky = np.full((h, w), 7, np.uint8)
        cseg.segment_into(np.ascontiguousarray(img), sky, None)  # no uncertainty output
        assert np.array_equal(sky, ps.astype(np.uint8))
        sky2 = np.full((h, w), 7, np.uint8)
        unc2 = np.zeros((h, w), np.float32)
        assert plain(np.ascontiguousarray(img).ctypes.data, w, h, sky2.ctypes.data, unc2.ctypes.data) == 0
        assert np.array_equal(sky2, sky) and np.array_equal(unc2, cu)
        n_sky += int(ps.sum())
    assert 0 < n_sky or shape == "single-leaf"


def test_workspace_checks(tmp_path):
    tree = _tree(
        [
            {"feature": 16, "threshold": 0.03, "left": 1, "right": 2, "counts": [1, 1]},
            {"counts": [1, 3]},
            {"counts": [4, 1]},
        ],
        [16],
    )
    cseg = CSegmenter.build(tree, "ws", out_dir=tmp_path)
    lib = ctypes.CDLL(str(cseg.lib_path))
    nbytes = lib.ssa_workspace_bytes
    nbytes.restype = ctypes.c_size_t
    nbytes.argtypes = [ctypes.c_int, ctypes.c_int]
    fn = lib.ssa_segment_ws
    fn.argtypes = [
        ctypes.c_void_p,
        ctypes.c_int,
        ctypes.c_int,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_size_t,
    ]
    img = IMAGES[-2]
    h, w = img.shape[:2]
    need = nbytes(w, h)
    assert need > 0 and nbytes(2, 5) == 0
    ws = np.zeros(need + 1, np.uint8)
    sky = np.zeros((h, w), np.uint8)
    assert fn(img.ctypes.data, w, h, sky.ctypes.data, None, ws.ctypes.data, need - 1) == -3
    assert (
        fn(img.ctypes.data + 0, w, h, sky.ctypes.data, None, ws.ctypes.data + 1, need) == 0
    )  # any alignment
    assert np.array_equal(sky, Segmenter(tree).segment(img)[0].astype(np.uint8))
    from ssa_sim.errors import InputError

    with pytest.raises(InputError, match="too small"):
        cseg.segment(np.zeros((2, 9, 3), np.uint8))
    with pytest.raises(ValueError, match="sky must be"):
        cseg.segment_into(img, np.zeros((h, w + 1), np.uint8))
    with pytest.raises(InputError):
        cseg.segment_into(img[:, ::2], np.zeros((h, (w + 1) // 2), np.uint8))  # not C-contiguous


def test_integer_bounds_are_exact():
    """k <= int_bound(t) exactly when f(k) <= t, for the integer-key features, at feature values and between."""
    from ssa_sim.vision.features.keys import INT_KEYS, int_bound

    rng = np.random.default_rng(3)
    for fid, (kmax, f) in INT_KEYS.items():
        ks = np.unique(np.concatenate([rng.integers(0, kmax + 1, 40), [0, 1, kmax - 1, kmax]]))
        for k in ks:
            for t in (
                f(int(k)),
                np.nextafter(f(int(k)), np.float32(-1)),
                np.nextafter(f(int(k)), np.float32(2)),
            ):
                b = int_bound(fid, float(t))
                assert b == -1 or f(b) <= t
                assert b == kmax or f(b + 1) > t
