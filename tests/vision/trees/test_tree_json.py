"""Tree JSON: round trip and malformed model files -> ModelFileError naming file and field."""

import json

import numpy as np
import pytest

from ssa_sim.errors import ModelFileError
from ssa_sim.vision.trees.j48 import J48Tree
from ssa_sim.vision.trees.model_file import load_tree


@pytest.fixture(scope="module")
def fitted():
    rng = np.random.default_rng(7)
    X = rng.random((6000, 3)).astype(np.float32)
    y = ((X[:, 0] > 0.4) & (X[:, 2] < 0.7)).astype(np.int64)
    return J48Tree(min_leaf=300, feature_ids=[4, 16, 33]).fit(X, y), X


def test_round_trip_is_exact(fitted, tmp_path):
    tree, X = fitted
    path = tmp_path / "t.json"
    tree.save(path, name="t", feature_names=["h", "texture", "fd_ycbcr"], training={"seed": 1})
    data = json.loads(path.read_text())
    assert data["format"] == "ssa_sim-tree" and data["version"] == 1
    assert data["features"] == [4, 16, 33] and data["training"]["seed"] == 1
    back = load_tree(path)
    assert np.array_equal(back.tree_.threshold, tree.tree_.threshold)
    assert np.array_equal(back.tree_.counts, tree.tree_.counts)
    assert np.array_equal(back.predict(X), tree.predict(X))
    assert np.array_equal(back.predict(X, m=0.5), tree.predict(X, m=0.5))
    assert np.allclose(back.feature_sigma_, tree.feature_sigma_)
    assert back.used_feature_ids() == tree.used_feature_ids()
    assert back.to_dict(name="t", feature_names=["h", "texture", "fd_ycbcr"])["nodes"] == data["nodes"]


def _write(tmp_path, data):
    p = tmp_path / "bad.json"
    p.write_text(data if isinstance(data, str) else json.dumps(data))
    return p


def _good(fitted):
    tree, _ = fitted
    return tree.to_dict(name="t")


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda d: d.update(format="other"), "format"),
        (lambda d: d.pop("version"), "version"),
        (lambda d: d.update(version=99), "version"),
        (lambda d: d.pop("nodes"), "nodes"),
        (lambda d: d.update(nodes=[]), "nodes"),
        (lambda d: d.update(features=[4, 16, 99]), "features[2]"),
        (lambda d: d.update(feature_sigma=[1.0]), "feature_sigma"),
        (lambda d: d["nodes"][0].pop("threshold"), "nodes[0].threshold"),
        (lambda d: d["nodes"][0].update(threshold="x"), "nodes[0].threshold"),
        (lambda d: d["nodes"][0].update(feature=5), "nodes[0].feature"),
        (lambda d: d["nodes"][0].update(left=0), "nodes[0].left"),
        (lambda d: d["nodes"][0].update(right=10_000), "nodes[0].right"),
        (lambda d: d["nodes"][-1].update(counts=[1]), "counts"),
    ],
)
def test_malformed_model_files(fitted, tmp_path, mutate, field):
    data = _good(fitted)
    mutate(data)
    p = _write(tmp_path, data)
    with pytest.raises(ModelFileError) as info:
        load_tree(p)
    msg = info.value.one_line()
    assert str(p) in msg and field in msg


def test_missing_and_unparsable_files(tmp_path):
    with pytest.raises(ModelFileError, match="not found"):
        load_tree(tmp_path / "nope.json")
    p = _write(tmp_path, '{"format": "ssa_sim-tree", ')
    with pytest.raises(ModelFileError, match="invalid JSON") as info:
        load_tree(p)
    assert "line 1" in info.value.one_line()
    p = _write(tmp_path, "[1, 2]")
    with pytest.raises(ModelFileError, match="expected a JSON object"):
        load_tree(p)


def test_shared_child_is_rejected(fitted, tmp_path):
    data = _good(fitted)
    inner = [k for k, n in enumerate(data["nodes"]) if "left" in n]
    assert inner, "fixture tree must have a split"
    k = inner[0]
    data["nodes"][k]["right"] = data["nodes"][k]["left"]
    with pytest.raises(ModelFileError, match="unreachable or has more than one parent"):
        load_tree(_write(tmp_path, data))
