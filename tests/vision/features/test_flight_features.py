"""Flight features 35-70 (features/flight.py), the shipped flight trees, their C export and model-file errors."""

import json
import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim.cli import main
from ssa_sim.errors import ModelFileError
from ssa_sim.vision.evaluate import DEFAULT_METHODS
from ssa_sim.vision.features.compute import compute_features, grey8
from ssa_sim.vision.features.flight import box_sum, hist8, otsu, otsu_threshold
from ssa_sim.vision.features.spec import (
    FEATURE_NAMES,
    FLIGHT_BF_FEATURES,
    FLIGHT_FEATURES,
    FLIGHT_NAMES,
    RGB_BASED,
)
from ssa_sim.vision.segmenter import ALIASES, MODEL_NAMES, Segmenter, load_segmenter, model_path
from ssa_sim.vision.trees.model_file import load_tree, tree_from_dict

SKY = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "sky"
FLIGHT = list(range(35, 71))
HAS_CC = shutil.which("cc") is not None or shutil.which("gcc") is not None


def _frames():
    """Real frames (as stored and 160x120) when the data is there, plus synthetic ones of awkward sizes."""
    out = []
    files = (
        sorted(SKY.glob("horizon_uav/*/images/*.jpg"))[::60][:3]
        + sorted(SKY.glob("labelme_facade/*/images/*.jpg"))[::300][:2]
    )
    for f in files:
        rgb = cv2.cvtColor(cv2.imread(str(f)), cv2.COLOR_BGR2RGB)
        out += [
            np.ascontiguousarray(rgb),
            np.ascontiguousarray(cv2.resize(rgb, (160, 120), interpolation=cv2.INTER_AREA)),
        ]
    rng = np.random.default_rng(1)
    out.append(rng.integers(0, 256, (37, 53, 3), dtype=np.uint8))
    out.append(np.full((8, 9, 3), 128, np.uint8))  # one value: Otsu has no split
    out.append(rng.integers(0, 256, (3, 3, 3), dtype=np.uint8))  # smaller than every window
    out.append(_horizon_frame())
    return out


def _horizon_frame(h=60, w=80, row=25):
    img = np.zeros((h, w, 3), np.uint8)
    img[:row] = (150, 180, 235)
    img[row:] = (60, 80, 40)
    img[row:, ::7] = (90, 100, 60)
    return img


FRAMES = _frames()


def _brute_box(img, k):
    r = k // 2
    p = np.pad(img.astype(np.int64), r, mode="edge")
    c = np.pad(p.cumsum(0).cumsum(1), ((1, 0), (1, 0)))
    return c[k:, k:] - c[:-k, k:] - c[k:, :-k] + c[:-k, :-k]


@pytest.mark.parametrize("k", [9, 17, 33])
def test_box_sums_are_exact_with_replicate_border(k):
    rng = np.random.default_rng(k)
    for shape in ((3, 3), (5, 40), (120, 160)):
        img = rng.integers(0, 256, shape, dtype=np.uint8)
        assert np.array_equal(box_sum(img, k), _brute_box(img, k))
        sq = img.astype(np.int32) ** 2
        assert np.array_equal(box_sum(sq, k), _brute_box(sq, k))


def test_otsu_matches_opencv_and_separability():
    for img in FRAMES[:-3]:
        y = grey8(img)
        t_cv, _ = cv2.threshold(y, 0, 255, cv2.THRESH_BINARY | cv2.THRESH_OTSU)
        t, eta = otsu(hist8(y))
        assert abs(t - t_cv) <= 1  # same criterion; OpenCV's float means may break a near-tie differently
        assert 0.0 <= eta <= 1.0
    two = np.zeros(100, np.uint8)
    two[50:] = 200
    assert otsu(hist8(two)) == (0, 1.0)  # two values: split between them, all variance explained
    assert otsu(hist8(np.full(10, 77, np.uint8))) == (77, 0.0)


def test_flight_features_on_a_horizon_frame():
    img = _horizon_frame()
    f = {i: compute_features(img, [i])[:, :, 0] for i in FLIGHT}
    y = grey8(img)
    t = otsu_threshold(hist8(y))
    assert np.array_equal(f[36] > 0, y > t)  # y_otsu: Otsu's decision is its sign
    assert np.all(f[61][:25] == 0) and np.all(f[61][26:] > 0)  # nothing Otsu calls ground above the sky
    assert np.all(f[67][:25] > 0) and np.all(f[67][25:] <= 0)  # above / below Otsu's horizon row 25
    for i in (41, 42, 43, 63, 64, 65):
        assert np.all(f[i] == f[i][0, 0])  # one value per frame
    assert f[43][0, 0] == np.float32(
        grey8(img)[0, 0] / 255.0
    )  # p90 is the grey of the sky (42 % of the frame)
    assert np.all(f[57][:25] == np.float32((235 - 150) / 255.0))
    assert np.all(f[56][:20] == 0) and f[56][40, 40] > 0  # flat sky, textured ground
    assert np.all(f[39][:6] == 0)  # top rows equal their own median


def test_flight_feature_sets():
    assert FLIGHT_FEATURES == tuple(range(1, 71))
    assert not set(FLIGHT_BF_FEATURES) & set(RGB_BASED)
    assert all(FEATURE_NAMES[i] == FLIGHT_NAMES[i] for i in FLIGHT)


def test_shipped_flight_trees_load_and_segment():
    assert MODEL_NAMES[:4] == ("hsv_tree", "full_tree", "tree_without_y", "bf_tree")
    assert {"flight_tree", "flight_bf_tree"} <= set(MODEL_NAMES)
    assert ALIASES["flight_bf"] == "flight_bf_tree"
    for old in (
        "hsv_tree",
        "full_tree",
        "tree_without_y",
        "bf_tree",
        "hsv_hand",
        "otsu_blue",
        "otsu_gray",
        "fisher_rgb",
    ):
        assert old in DEFAULT_METHODS
    assert {"flight_tree", "flight_bf_tree"} <= set(DEFAULT_METHODS)
    bf = load_segmenter("flight_bf_tree")
    assert set(bf.used_ids) <= set(FLIGHT_BF_FEATURES)
    assert any(i > 34 for i in load_segmenter("flight_tree").used_ids)
    img = _horizon_frame()
    img[:25] = (205, 212, 232)  # a bright hazy sky: the trees call frames whose p90 grey is below ~0.73 dark
    for seg in (bf, load_segmenter("flight_tree")):
        sky, unc = seg.segment(img)
        assert sky[:20].mean() > 0.9 and sky[30:].mean() < 0.1, seg.name
        assert unc.dtype == np.float32


def _chain(ids, ref):
    feats = compute_features(ref, ids).reshape(-1, len(ids))
    nodes = []
    for k, i in enumerate(ids):
        me = len(nodes)
        t = float(np.quantile(feats[:, k], 0.6, method="lower"))  # a feature value: ties at <= must agree
        nodes.append({"feature": i, "threshold": t, "left": me + 1, "right": me + 2, "counts": [1, 1]})
        nodes.append({"counts": [k % 3, 1 + k]})
    nodes.append({"counts": [7, 2]})
    data = {
        "format": "ssa_sim-tree",
        "version": 1,
        "features": ids,
        "feature_sigma": [1.0] * len(ids),
        "nodes": nodes,
    }
    return Segmenter(tree_from_dict(data), name="chain")


def _flight_segmenter(which: str):
    if which == "chain":
        return _chain(FLIGHT, FRAMES[1] if len(FRAMES) > 4 else FRAMES[-1])
    name, _, m = which.partition("@")
    return load_segmenter(name, m=float(m)) if m else load_segmenter(name)


# One case per tree and C build, so that xdist spreads the compiles.
@pytest.mark.skipif(not HAS_CC, reason="no C compiler")
@pytest.mark.parametrize("native", [False, True])
@pytest.mark.parametrize("which", ["flight_tree", "flight_bf_tree", "flight_bf_tree@0.5", "chain"])
def test_flight_trees_bit_exact_in_c(which, native, tmp_path):
    from ssa_sim.vision.cgen.csegmenter import CSegmenter

    seg = _flight_segmenter(which)
    c = CSegmenter.build(seg.tree, seg.name, m=seg.m, out_dir=tmp_path, native=native)
    for img in FRAMES:
        a, ua = seg.segment(img)
        b, ub = c.segment(img)
        assert np.array_equal(a, b), (seg.name, img.shape)
        assert np.array_equal(ua.view(np.uint32), ub.view(np.uint32)), (seg.name, img.shape)


@pytest.mark.skipif(not HAS_CC, reason="no C compiler")
def test_flight_feature_planes_bit_exact_in_c(tmp_path):
    import ctypes

    from ssa_sim.vision.cgen.compile import compile_shared
    from ssa_sim.vision.cgen.plan import plan
    from ssa_sim.vision.cgen.render import render

    src = render(plan(FLIGHT, debug_planes=True), "sky = 0; unc = 0.0f;", debug_planes=True)
    lib = ctypes.CDLL(str(compile_shared(src, tmp_path)))
    for img in FRAMES:
        img = np.ascontiguousarray(img)
        h, w = img.shape[:2]
        planes = np.full((len(FLIGHT), h * w), np.nan, np.float32)
        ctypes.c_void_p.in_dll(lib, "ssa_debug_planes").value = planes.ctypes.data
        sky = np.zeros(h * w, np.uint8)
        assert (
            lib.ssa_segment(ctypes.c_void_p(img.ctypes.data), w, h, ctypes.c_void_p(sky.ctypes.data), None)
            == 0
        )
        ref = compute_features(img, FLIGHT).reshape(h * w, -1).T
        for k, fid in enumerate(FLIGHT):
            assert np.array_equal(ref[k].view(np.uint32), planes[k].view(np.uint32)), (fid, img.shape)


def _flight_json():
    return json.loads(model_path("flight_bf_tree").read_text())


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda d: d["features"].__setitem__(0, 99), "features[0]"),
        (
            lambda d: d["feature_names"].__setitem__(0, "b_otsu"),
            "feature_names[0]",
        ),  # feature 35's name for 8
        (lambda d: d["feature_names"].__setitem__(-1, FEATURE_NAMES[36]), "feature_names"),
        (
            lambda d: d["feature_names"].__setitem__(1, []),
            "feature_names[1]",
        ),  # not a string (was a TypeError)
        (lambda d: d["feature_names"].__setitem__(2, {"a": 1}), "feature_names[2]"),
    ],
)
def test_model_naming_unknown_feature_is_rejected(tmp_path, mutate, field):
    data = _flight_json()
    mutate(data)
    p = tmp_path / "flight_bf_tree.json"
    p.write_text(json.dumps(data))
    with pytest.raises(ModelFileError) as info:
        load_tree(p)
    assert str(p) in info.value.one_line() and field in info.value.one_line()


def test_truncated_or_unknown_feature_model_exits_2_one_line(tmp_path, capsys):
    d = tmp_path / "data"
    (d / "images").mkdir(parents=True)
    (d / "masks").mkdir()
    cv2.imwrite(str(d / "images" / "a.png"), _horizon_frame())
    cv2.imwrite(
        str(d / "masks" / "a.png"),
        np.where(np.arange(60)[:, None] < 25, 255, 0).astype(np.uint8).repeat(80, 1),
    )
    text = model_path("flight_bf_tree").read_text()
    trees = tmp_path / "trees"
    trees.mkdir()
    for broken in (text[: len(text) // 2], text.replace('"features": [\n  8,', '"features": [\n  199,', 1)):
        (trees / "flight_bf_tree.json").write_text(broken)
        out = tmp_path / "out"
        rc = main(
            [
                "eval-seg",
                "--data",
                str(d),
                "--methods",
                "flight_bf_tree",
                "--trees",
                str(trees),
                "--out",
                str(out),
            ]
        )
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and err[0].startswith("error: ") and "flight_bf_tree.json" in err[0]
        assert "Traceback" not in err[0] and not out.exists()
        rc = main(["export-c", "--tree", str(trees / "flight_bf_tree.json"), "--out", str(tmp_path / "x.c")])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and not (tmp_path / "x.c").exists()


def test_train_flight_trees_deterministic_with_groups(tmp_path):
    rng = np.random.default_rng(0)
    d = tmp_path / "sky" / "toy"
    (d / "images").mkdir(parents=True)
    (d / "masks").mkdir()
    for k in range(6):
        hor = int(rng.integers(10, 30))
        img = np.zeros((40, 48, 3), np.uint8)
        img[:hor] = (180 + 10 * k, 200, 240)
        img[hor:] = rng.integers(0, 150, (40 - hor, 48, 3))
        mask = np.zeros((40, 48), np.uint8)
        mask[:hor] = 255
        name = f"clip{k % 3}-converted.mp4-00_{k}.png"  # grouped by the part before '-converted'
        cv2.imwrite(str(d / "images" / name), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(d / "masks" / name), mask)
    cfg = tmp_path / "train.yaml"
    cfg.write_text(
        f"""
seed: 5
data_root: {tmp_path / "sky"}
size: 32
n_pixels: 3000
min_leaf: 50
summary_name: flight_summary.json
sources:
  toy: {{path: toy, groups: [clip0, clip1]}}
calibration:
  train_sources: {{toy: {{path: toy, groups: [clip0]}}}}
  val_sources: {{toy_val: {{path: toy, groups: [clip1]}}}}
  m_grid: [-0.5, 0.0]
trees:
  flight_bf_tree: {{features: flight_bf, min_leaf: 200}}
  flight_tree: {{features: flight}}
"""
    )
    for out in ("a", "b"):
        assert main(["train-tree", "--config", str(cfg), "--out", str(tmp_path / out)]) == 0
    for name in ("flight_tree", "flight_bf_tree"):
        a = (tmp_path / "a" / f"{name}.json").read_text()
        assert a == (tmp_path / "b" / f"{name}.json").read_text()
        data = json.loads(a)
        assert data["training"]["sources"]["toy"]["images"] == 4  # clip2 left out
        assert data["features"] == list(FLIGHT_BF_FEATURES if name == "flight_bf_tree" else FLIGHT_FEATURES)
        assert data["training"]["min_leaf"] == (200 if name == "flight_bf_tree" else 50)  # per-tree override
    assert (tmp_path / "a" / "flight_summary.json").is_file() and not (
        tmp_path / "a" / "training_summary.json"
    ).exists()
    cfg.write_text(cfg.read_text().replace("features: flight}", "features: [3, 99]}"))
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp_path / "c")]) == 2
