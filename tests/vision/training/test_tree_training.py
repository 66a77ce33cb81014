"""train-tree on a tiny synthetic mask folder: valid models, deterministic, config errors exit 2."""

import json

import cv2
import numpy as np
import pytest

from ssa_sim.cli import main
from ssa_sim.vision.segmenter import Segmenter


@pytest.fixture
def setup(tmp_path):
    rng = np.random.default_rng(0)
    d = tmp_path / "sky" / "toy"
    (d / "images").mkdir(parents=True)
    (d / "masks").mkdir()
    for k in range(6):
        hor = int(rng.integers(10, 30))
        img = np.zeros((40, 48, 3), np.uint8)
        img[:hor] = (90 + 10 * k, 140, 230)
        img[hor:] = rng.integers(0, 150, (40 - hor, 48, 3))
        mask = np.zeros((40, 48), np.uint8)
        mask[:hor] = 255
        mask[hor, :5] = 128
        cv2.imwrite(str(d / "images" / f"seq{k % 2}_{k:03d}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(d / "masks" / f"seq{k % 2}_{k:03d}.png"), mask)
    cfg = tmp_path / "train.yaml"
    cfg.write_text(
        f"""
seed: 3
data_root: {tmp_path / "sky"}
size: 32
n_pixels: 3000
min_leaf: 50
sources:
  toy: {{path: toy, prefixes: [seq0, seq1]}}
augment: {{copies: 1}}
calibration:
  train_sources: {{toy: {{path: toy, prefixes: [seq0]}}}}
  val_sources: {{toy_val: {{path: toy, prefixes: [seq1]}}}}
  m_grid: [-0.5, 0.0, 0.5]
trees:
  hsv_tree: {{features: hsv}}
  bf_tree: {{features: bf}}
"""
    )
    return cfg, tmp_path


def test_train_tree_writes_valid_deterministic_models(setup):
    cfg, tmp = setup
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "a")]) == 0
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "b")]) == 0
    for name in ("hsv_tree", "bf_tree"):
        a = (tmp / "a" / f"{name}.json").read_text()
        assert a == (tmp / "b" / f"{name}.json").read_text()
        data = json.loads(a)
        assert data["operating_m"] in (-0.5, 0.0, 0.5)
        assert data["training"]["n_pixels"] == 3000
        seg = Segmenter.from_file(tmp / "a" / f"{name}.json")
        img = np.zeros((20, 20, 3), np.uint8)
        img[:10] = (100, 140, 230)
        sky, _ = seg.segment(img)
        assert sky[:10].mean() > 0.9 and sky[10:].mean() < 0.1
    assert set(json.loads((tmp / "b" / "hsv_tree.json").read_text())["features"]) == {4, 5, 6}


@pytest.mark.parametrize(
    "edit, field",
    [
        (lambda s: s.replace("n_pixels: 3000", "n_pixels: lots"), "n_pixels"),
        (lambda s: s.replace("min_leaf: 50", "min_leaf: 50\nbogus: 1"), "bogus"),
        (lambda s: s.replace("path: toy, prefixes: [seq0, seq1]", "path: missing"), "sources.toy.path"),
        (lambda s: s.replace("{features: hsv}", "{features: rainbow}"), "trees.hsv_tree.features"),
    ],
)
def test_bad_config_exits_2(setup, capsys, edit, field):
    cfg, tmp = setup
    cfg.write_text(edit(cfg.read_text()))
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "c")]) == 2
    err = capsys.readouterr().err
    assert field in err and str(cfg) in err and "Traceback" not in err


def test_sky_images_only_and_extra_folds(setup):
    """`sky_images_only` drops images without sky; `extra_folds` adds its (fold, source) scores."""
    from ssa_sim.vision.training.config import load_config
    from ssa_sim.vision.training.train import load_sources, train_trees

    cfg_path, tmp = setup
    d = tmp / "sky" / "toy"
    cv2.imwrite(str(d / "images" / "seq1_900.png"), np.full((40, 48, 3), 200, np.uint8))
    cv2.imwrite(str(d / "masks" / "seq1_900.png"), np.zeros((40, 48), np.uint8))
    text = cfg_path.read_text().replace(
        "  m_grid:",
        "  extra_folds:\n    - train_sources: {toy: {path: toy, prefixes: [seq1]}}\n"
        "      val_sources: {toy_v0: {path: toy, prefixes: [seq0], sky_images_only: true}}\n  m_grid:",
    )
    cfg_path.write_text(text)
    cfg = load_config(cfg_path)
    both = {"all": cfg.sources["toy"], "sky": cfg.sources["toy"].model_copy(update={"sky_images_only": True})}
    got = load_sources(cfg, tmp / "sky", cfg_path, both)
    assert len(got["all"]) == 7 and len(got["sky"]) == 6
    assert all(np.any(s.mask == 255) for s in got["sky"])
    summary = train_trees(cfg, cfg_path, tmp / "out", progress=False)
    assert summary["trees"]["bf_tree"]["operating_m"] in (-0.5, 0.0, 0.5)
    table = json.loads((tmp / "out" / "bf_tree.json").read_text())["training"]["calibration"]["table"]
    for _m, mean, per in table:
        assert set(per) == {"toy_val", "fold1.toy_v0"}
        assert mean == pytest.approx(np.mean(list(per.values())), abs=1e-3)
