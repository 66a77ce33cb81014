"""Gated trees: a root test on a frame-level feature, each side learned from its own frames (issue #11)."""

import json

import cv2
import numpy as np
import pytest

from ssa_sim.cli import main
from ssa_sim.vision.features.compute import compute_features
from ssa_sim.vision.segmenter import Segmenter
from ssa_sim.vision.trees.j48 import J48Tree
from ssa_sim.vision.trees.model_file import tree_from_dict

ETA_B = 63


def test_gated_tree_routes_each_row_to_its_side_and_round_trips():
    rng = np.random.default_rng(0)
    X = rng.random((4000, 3)).astype(np.float32)
    y = (X[:, 1] + 0.2 * X[:, 0] > 0.6).astype(int)
    up = X[:, 2] > 0.5
    lo = J48Tree(min_leaf=20, feature_ids=[1, 2, ETA_B]).fit(X[~up], y[~up])
    hi = J48Tree(min_leaf=20, feature_ids=[1, 2, ETA_B]).fit(X[up], 1 - y[up])  # the other side disagrees
    g = J48Tree.gated(2, 0.5, lo, hi, X)
    want = np.where(up, hi.predict(X), lo.predict(X))
    assert np.array_equal(g.predict(X), want) and not np.array_equal(lo.predict(X), want)
    assert g.n_leaves_ == lo.n_leaves_ + hi.n_leaves_ and g.tree_.depth() == 1 + max(
        lo.tree_.depth(), hi.tree_.depth()
    )
    back = tree_from_dict(json.loads(g.to_json(name="g")))
    assert np.array_equal(back.predict(X), want)
    with pytest.raises(ValueError):
        J48Tree.gated(0, 0.5, lo, J48Tree(min_leaf=20, feature_ids=[1, 2, 4]).fit(X, y), X)


def _write(d, name, img, mask):
    cv2.imwrite(str(d / "images" / f"{name}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(d / "masks" / f"{name}.png"), mask)


@pytest.fixture
def setup(tmp_path):
    """'uav': a flat sky over dark ground (Otsu separates it: eta high); 'street': noise everywhere."""
    rng = np.random.default_rng(1)
    for s in ("uav", "street"):
        (tmp_path / "sky" / s / "images").mkdir(parents=True)
        (tmp_path / "sky" / s / "masks").mkdir()
    etas = {"uav": [], "street": []}
    for k in range(6):
        hor = int(rng.integers(12, 24))
        mask = np.zeros((36, 36), np.uint8)
        mask[:hor] = 255
        uav = np.zeros((36, 36, 3), np.uint8)
        uav[:hor] = (120, 150, 200)
        uav[hor:] = rng.integers(0, 60, (36 - hor, 36, 3))
        street = rng.integers(0, 256, (36, 36, 3)).astype(np.uint8)
        street[:hor] = (150, 150, 150)  # a grey sky
        for s, img in (("uav", uav), ("street", street)):
            _write(tmp_path / "sky" / s, f"{s}{k}", img, mask)
            etas[s].append(float(compute_features(img, [ETA_B])[0, 0, 0]))
    assert min(etas["uav"]) > max(etas["street"])
    t = (min(etas["uav"]) + max(etas["street"])) / 2
    cfg = tmp_path / "train.yaml"
    cfg.write_text(f"""
seed: 3
data_root: {tmp_path / "sky"}
size: 32
n_pixels: 3000
min_leaf: 50
sources:
  uav: {{path: uav, share: 0.5}}
  street: {{path: street, share: 0.5}}
trees:
  gated: {{features: [8, 9, 35, {ETA_B}], gate: {{feature: {ETA_B}, threshold: {t}, sources: {{uav: 1.0}}}}}}
  plain: {{features: [8, 9, 35, {ETA_B}]}}
""")
    return cfg, tmp_path, t


def test_train_tree_learns_the_gate_deterministically(setup):
    cfg, tmp, t = setup
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "a")]) == 0
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "b")]) == 0
    a = (tmp / "a" / "gated.json").read_text()
    assert a == (tmp / "b" / "gated.json").read_text()
    data = json.loads(a)
    root = data["nodes"][0]
    assert root["feature"] == ETA_B and root["threshold"] == float(np.float32(t))
    below, above = data["training"]["gate"]["samples"]
    assert set(above) == {"uav"} and set(below) == {"street"}  # each side learned from its own frames
    seg = Segmenter.from_file(tmp / "a" / "gated.json")
    assert seg.used_ids[-1] == ETA_B


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("gate: {feature: 63,", "gate: {feature: 8,", "trees.gated.gate.feature"),
        ("sources: {uav: 1.0}", "sources: {moon: 1.0}", "trees.gated.gate.sources"),
        ("sources: {uav: 1.0}", "sources: {uav: 0.5}", "trees.gated.gate.sources"),
        ("threshold: ", "threshold: 5", "trees.gated.gate.threshold"),
    ],
)
def test_a_bad_gate_exits_2_naming_the_field(setup, capsys, old, new, field):
    cfg, tmp, _ = setup
    cfg.write_text(cfg.read_text().replace(old, new, 1))
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "a")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0] and "Traceback" not in err[0], err
    assert not (tmp / "a").exists() or not any((tmp / "a").iterdir())


def test_straightness_tells_a_horizon_from_a_skyline():
    from ssa_sim.vision.features.flight import straight_line_rms

    h, w = 40, 48
    tilted = np.zeros((h, w, 3), np.uint8)
    jagged = np.zeros((h, w, 3), np.uint8)
    for x in range(w):
        tilted[: 10 + x // 3, x] = (120, 150, 220)  # a banked horizon: column counts on a line
        jagged[: (30 if (x // 6) % 2 else 5), x] = (120, 150, 220)  # roofs and gaps
    s_t, s_j = (compute_features(img, [69, 70])[0, 0] for img in (tilted, jagged))
    assert s_t[0] < 0.01 and s_t[1] < 0.01 and s_j[0] > 0.2 and s_j[1] > 0.2
    # The recipe: exact sums, the residual of the least-squares line; 0 for one column or a flat frame.
    c = np.array([3, 7, 4, 9, 1], np.int64)
    fit = np.polyfit(np.arange(5), c, 1)
    want = np.sqrt(np.mean((c - np.polyval(fit, np.arange(5))) ** 2)) / 10
    assert abs(float(straight_line_rms(c, 10)) - want) < 1e-6
    assert straight_line_rms(np.array([5]), 10) == 0 and straight_line_rms(np.zeros(7, np.int64), 10) == 0
    flat = np.full((h, w, 3), 77, np.uint8)
    assert np.all(compute_features(flat, [69, 70]) == 0)


def test_a_gate_on_the_low_side_learns_that_side_from_its_sources(setup):
    cfg, tmp, t = setup
    text = cfg.read_text().replace(f"threshold: {t}, sources", f"threshold: {t}, side: below, sources")
    cfg.write_text(text.replace("sources: {uav: 1.0}", "sources: {street: 1.0}"))
    assert main(["train-tree", "--config", str(cfg), "--out", str(tmp / "a")]) == 0
    data = json.loads((tmp / "a" / "gated.json").read_text())
    left, right = data["training"]["gate"]["samples"]
    assert set(left) == {"street"} and set(right) == {"uav"}  # street frames (low eta) on the left
