"""Segmenter: whole-image inference, uncertainty, shipped models, threshold shift."""

import numpy as np
import pytest

from ssa_sim.errors import InputError, ModelFileError
from ssa_sim.vision.features.spec import FLIGHT_BF_FEATURES, FLIGHT_FEATURES
from ssa_sim.vision.segmenter import MODEL_NAMES, Segmenter, load_segmenter, model_path
from ssa_sim.vision.trees.j48 import J48Tree
from ssa_sim.vision.trees.model_file import tree_from_dict


def _blue_tree():
    # B (feature 3) <= 0.5: not sky (90 / 10) else: V (feature 6) <= 0.3: not sky (40 / 20) else sky (5 / 95)
    nodes = [
        {"feature": 3, "threshold": 0.5, "left": 1, "right": 2, "counts": [135, 125]},
        {"counts": [90, 10]},
        {"feature": 6, "threshold": 0.3, "left": 3, "right": 4, "counts": [45, 115]},
        {"counts": [40, 20]},
        {"counts": [5, 95]},
    ]
    return tree_from_dict(
        {
            "format": "ssa_sim-tree",
            "version": 1,
            "features": [3, 6],
            "feature_sigma": [0.2, 0.2],
            "nodes": nodes,
        }
    )


def test_segment_synthetic_image():
    img = np.zeros((12, 16, 3), np.uint8)
    img[:5] = (100, 150, 230)  # bright blue: sky leaf
    img[5:8] = (10, 10, 70)  # dark blue: B <= 0.5 -> not sky (V = 70/255 irrelevant)
    img[8:] = (60, 60, 60)
    img[8:, 8:] = (20, 20, 200)  # B > 0.5, V = 200/255 > 0.3: sky
    seg = Segmenter(_blue_tree())
    assert seg.used_ids == [3, 6]
    sky, unc = seg.segment(img)
    assert sky.shape == (12, 16) and sky.dtype == bool and unc.dtype == np.float32
    expected = np.zeros((12, 16), bool)
    expected[:5] = True
    expected[8:, 8:] = True
    assert np.array_equal(sky, expected)
    assert np.allclose(unc[0, 0], 0.05) and np.allclose(unc[6, 0], 0.1)


def test_segment_rejects_bad_images():
    seg = Segmenter(_blue_tree())
    with pytest.raises(InputError):
        seg.segment(np.zeros((4, 4, 3), np.float32))
    with pytest.raises(InputError):
        seg.segment(np.zeros((4, 4), np.uint8))


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_shipped_models_load_and_run(name):
    assert model_path(name).is_file()
    seg = load_segmenter(name)
    assert seg.used_ids
    # the paper's trees use the paper's 34 features; the flight trees their own candidate sets
    allowed = {"flight_tree": FLIGHT_FEATURES, "flight_bf_tree": FLIGHT_BF_FEATURES}.get(name, range(1, 35))
    assert set(seg.used_ids) <= set(allowed)
    if name == "hsv_tree":
        assert set(seg.used_ids) <= {4, 5, 6}
    if name == "bf_tree":
        assert set(seg.used_ids) <= {*range(7, 17), *range(18, 22), *range(25, 30), 33, 34}
    if name == "tree_without_y":
        assert 17 not in seg.used_ids
    rng = np.random.default_rng(0)
    img = rng.integers(0, 256, (30, 40, 3), dtype=np.uint8)
    sky, unc = seg.segment(img)
    assert sky.shape == (30, 40) and np.all((unc >= 0) & (unc <= 0.5))


def test_default_and_unknown_names():
    assert load_segmenter().name == "bf_tree"
    assert load_segmenter("bf").name == "bf_tree"
    with pytest.raises(ModelFileError, match="unknown tree"):
        load_segmenter("nope")


def test_threshold_shift_trades_recall_for_precision():
    rng = np.random.default_rng(4)
    n = 40000
    X = rng.random((n, 2)).astype(np.float32)
    y = (X[:, 0] + 0.5 * X[:, 1] + 0.25 * rng.standard_normal(n) > 0.9).astype(np.int64)
    tree = J48Tree(min_leaf=400, feature_ids=[3, 30]).fit(X, y)
    assert tree.n_leaves_ >= 3
    Xt = rng.random((n, 2)).astype(np.float32)
    yt = Xt[:, 0] + 0.5 * Xt[:, 1] + 0.25 * rng.standard_normal(n) > 0.9
    prec, rec = [], []
    for m in np.linspace(-1, 1, 9):
        p = tree.predict(Xt, m=m).astype(bool)
        tp = np.sum(p & yt)
        prec.append(tp / p.sum())
        rec.append(tp / yt.sum())
    assert np.all(np.diff(rec) <= 0) and rec[0] > rec[-1] + 0.2
    assert np.all(np.diff(prec) >= -1e-3) and prec[-1] > prec[0] + 0.1
    # m = 0 is the tree as learned.
    assert np.array_equal(tree.predict(Xt, m=0.0), tree.predict(Xt))


def test_compiled_walk_matches_numpy_walk():
    from ssa_sim.vision.trees.flat import apply_flat

    seg = load_segmenter("full_tree", m=-0.3)
    rng = np.random.default_rng(1)
    sigma = seg.tree.feature_sigma_[[seg.tree.feature_ids_.index(i) for i in seg.used_ids]]
    centre = np.array([float(np.median(seg.thresholds[seg.tree.tree_.feature >= 0]))] * len(seg.used_ids))
    feats = (centre + sigma * rng.standard_normal((5000, len(seg.used_ids))) * 3).astype(np.float32)
    assert seg._sk is not None  # sklearn's compiled tree could be rebuilt
    assert np.array_equal(seg.leaves(feats), apply_flat(seg._local, feats))
