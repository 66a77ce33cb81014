"""eval-seg on a tiny temporary mask folder: metrics by hand, ignore pixels, outputs, errors."""

import json
import warnings

import cv2
import numpy as np
import pytest

from ssa_sim.cli import main
from ssa_sim.vision.evaluate import M_VALUES, confusion, scores


def _tree_json(path):
    # sky iff B (feature 3) > 0.5
    nodes = [
        {"feature": 3, "threshold": 0.5, "left": 1, "right": 2, "counts": [90, 10]},
        {"counts": [80, 5]},
        {"counts": [10, 5]},
    ]
    # the right leaf must predict sky: counts (not sky, sky)
    nodes[2]["counts"] = [5, 10]
    data = {"format": "ssa_sim-tree", "version": 1, "features": [3], "feature_sigma": [0.1], "nodes": nodes}
    path.write_text(json.dumps(data))


@pytest.fixture
def folder(tmp_path):
    d = tmp_path / "data"
    (d / "images").mkdir(parents=True)
    (d / "masks").mkdir()
    # image a: top 3 rows blue (predicted sky), bottom 5 rows grey. Truth: top 4 rows sky, one of them 128.
    a = np.full((8, 8, 3), 90, np.uint8)
    a[:3] = (40, 60, 220)
    ma = np.zeros((8, 8), np.uint8)
    ma[:4] = 255
    ma[0] = 128  # ignored row (predicted sky, labelled 128)
    # image b: all blue predicted sky, truth: left half sky.
    b = np.zeros((8, 8, 3), np.uint8)
    b[:] = (30, 30, 200)
    mb = np.zeros((8, 8), np.uint8)
    mb[:, :4] = 255
    for name, img, m in (("a", a, ma), ("b", b, mb)):
        cv2.imwrite(str(d / "images" / f"{name}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(d / "masks" / f"{name}.png"), m)
    trees = tmp_path / "trees"
    trees.mkdir()
    _tree_json(trees / "bf_tree.json")
    return d, trees, tmp_path / "out"


def test_confusion_by_hand():
    pred = np.array([[1, 1, 0, 0]], bool)
    mask = np.array([[255, 0, 255, 128]], np.uint8)
    assert confusion(pred, mask).tolist() == [1, 1, 1, 0]
    s = scores([1, 1, 1, 0])
    assert s["precision"] == 0.5 and s["recall"] == 0.5 and s["iou"] == pytest.approx(1 / 3)
    assert scores([0, 0, 0, 5])["precision"] is None


def test_curve_grid_step_and_members():
    # step 0.1 over [-1, 1]: 21 shifts, m = 0 (the learned tree) exactly, and the earlier step-0.2 grid's
    # points bit for bit (so old and new curves.json agree where they overlap)
    assert len(M_VALUES) == 21
    assert np.allclose(np.diff(M_VALUES), 0.1, atol=1e-12)
    assert M_VALUES[10] == 0.0 and not np.signbit(M_VALUES[10])
    assert M_VALUES[::2].tobytes() == np.round(np.linspace(-1.0, 1.0, 11), 3).tobytes()
    assert M_VALUES.tolist()[:3] == [-1.0, -0.9, -0.8] and M_VALUES[-1] == 1.0


def test_eval_seg_on_tiny_folder(folder):
    d, trees, out = folder
    rc = main(
        [
            "eval-seg",
            "--data",
            str(d),
            "--methods",
            "bf_tree",
            "hsv_hand",
            "--trees",
            str(trees),
            "--out",
            str(out),
            "--size",
            "0",
        ]
    )
    assert rc == 0
    metrics = json.loads((out / "metrics.json").read_text())
    # image a: predicted rows 0-2 (row 0 ignored) -> tp = 2 rows = 16; fn = row 3 = 8; fp = 0; tn = rows 4-7 = 32
    # image b: everything predicted: tp = 32, fp = 32, fn = 0, tn = 0
    bf = metrics["bf_tree"]
    assert (bf["tp"], bf["fp"], bf["fn"], bf["tn"]) == (48, 32, 8, 32)
    assert bf["precision"] == pytest.approx(48 / 80)
    assert bf["recall"] == pytest.approx(48 / 56)
    assert bf["iou"] == pytest.approx(48 / 88)
    assert set(metrics) == {"bf_tree", "hsv_hand"}
    assert sum(metrics["hsv_hand"][k] for k in ("tp", "fp", "fn", "tn")) == 120  # 128 - 8 ignored pixels
    sub = json.loads((out / "metrics_sky25.json").read_text())
    assert sub["bf_tree"]["tp"] == 48  # both images have > 25 % sky (3/7 and 1/2)
    curves = json.loads((out / "curves.json").read_text())
    assert curves["all"]["bf_tree"]["param"] == M_VALUES.tolist()
    assert len(curves["all"]["bf_tree"]["points"]) == len(M_VALUES)
    for f in ("pr_all.png", "pr_sky25.png", "sky_hist.png", "per_image.csv"):
        assert (out / f).is_file()


def test_eval_seg_bad_model_exits_2(folder, capsys):
    d, trees, out = folder
    (trees / "bf_tree.json").write_text('{"format": "ssa_sim-tree", "version": 1, "features": [3]}')
    rc = main(
        ["eval-seg", "--data", str(d), "--methods", "bf_tree", "--trees", str(trees), "--out", str(out)]
    )
    assert rc == 2
    err = capsys.readouterr().err
    assert "bf_tree.json" in err and "nodes" in err and "Traceback" not in err
    assert not out.exists()


def test_eval_seg_bad_folder_and_method(tmp_path, folder, capsys):
    d, trees, out = folder
    assert main(["eval-seg", "--data", str(tmp_path / "none"), "--out", str(out)]) == 2
    assert main(["eval-seg", "--data", str(d), "--methods", "magic", "--out", str(out)]) == 2
    assert "magic" in capsys.readouterr().err


def test_no_curves_writes_no_curve_outputs_and_no_warning(folder):
    # issue 30: --no-curves wrote pr_all.png with an empty legend (matplotlib's "No artists with labels")
    # and a curves.json of empty lists; now the curve outputs are left out and nothing warns.
    d, trees, out = folder
    argv = ["eval-seg", "--data", str(d), "--methods", "bf_tree", "hsv_hand", "--trees", str(trees)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc = main([*argv, "--out", str(out), "--size", "0", "--no-curves"])
    assert rc == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "metrics.json",
        "metrics_sky25.json",
        "per_image.csv",
        "sky_hist.png",
    ]
    assert json.loads((out / "metrics.json").read_text())["bf_tree"]["tp"] == 48
