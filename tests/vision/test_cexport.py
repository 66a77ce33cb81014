"""Generated C (tree + features) agrees with the Python segmenter pixel for pixel."""

import ctypes
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim.vision import features as F
from ssa_sim.vision.cexport import CSegmenter, compile_shared, generate_c
from ssa_sim.vision.segmenter import Segmenter
from ssa_sim.vision.tree import tree_from_dict

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None, reason="no C compiler")

SKY = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "sky"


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
    return tree_from_dict({"format": "ssa_sim-tree", "version": 1, "features": list(ids), "feature_sigma": [1.0] * len(ids), "nodes": nodes})


@pytest.fixture(scope="module", params=[False, True], ids=["portable", "native"])
def chain_lib(request, tmp_path_factory):
    ids = list(range(1, 35))
    ref = IMAGES[1] if len(IMAGES) > 3 else IMAGES[-2]
    feats = F.compute_features(ref, ids).reshape(-1, 34)
    # Thresholds that are feature values (ties at `<=` make any rounding difference visible).
    thr = [float(np.quantile(feats[:, k], 0.6, method="lower")) for k in range(34)]
    tree = _chain_tree(ids, thr)
    src = generate_c(tree, "chain", debug_planes=True)
    lib = compile_shared(src, tmp_path_factory.mktemp("cseg"), native=request.param)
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
        py = F.compute_features(img, ids)
        for k, i in enumerate(ids):
            diff = planes[k].view(np.uint32) != np.ascontiguousarray(py[:, :, k]).view(np.uint32)
            assert not diff.any(), f"feature {i} ({F.FEATURE_NAMES[i]}) differs at {diff.sum()} pixels of {img.shape}"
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


@pytest.mark.parametrize("name", ["bf_tree", "full_tree"])
def test_shipped_tree_agrees(name, tmp_path):
    from ssa_sim.vision.segmenter import load_segmenter

    seg = load_segmenter(name)  # both models ship: a missing one must fail, not skip
    for m in (0.0, 0.5):
        s = seg.with_shift(m)
        cseg = CSegmenter.build(s.tree, name, m=m, out_dir=tmp_path, native=True)
        for img in IMAGES:
            ps, pu = s.segment(img)
            cs, cu = cseg.segment(img)
            assert np.array_equal(ps, cs), f"{name} m={m} {img.shape}: {(ps != cs).sum()} pixels differ"
            assert np.array_equal(pu, cu)


def test_missing_compiler_is_a_clear_error(monkeypatch):
    import ssa_sim.vision.cexport as cx
    from ssa_sim.errors import InputError

    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(cx.shutil, "which", lambda name: None)
    with pytest.raises(InputError, match="no C compiler found"):
        cx.compile_shared("int x;")
