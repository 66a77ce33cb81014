"""J48 pruning port: WEKA addErrs values, noisy splits pruned, clean splits kept, subtree raising."""

import math

import numpy as np
import pytest

from ssa_sim.vision.trees.j48 import J48Tree
from ssa_sim.vision.trees.pruning import _counts, _Node, add_errs, estimated_errors, java_float, prune


def _wilson_cc(n, e, z):
    """Hand formula (C4.5 / WEKA): upper limit of the binomial CI with continuity correction, times n."""
    f = (e + 0.5) / n
    upper = (f + z * z / (2 * n) + z * math.sqrt(f / n - f * f / n + z * z / (4 * n * n))) / (1 + z * z / n)
    return upper * n - e


Z05 = 1.6448536269514722  # normal quantile at 0.95 (CF = 0.05)
Z25 = 0.6744897501960817  # at 0.75 (CF = 0.25, J48's default)


def test_add_errs_matches_hand_values():
    # Values from the formula evaluated by hand (independently written above), WEKA's Stats.addErrs cases.
    assert add_errs(100, 10, 0.05) == pytest.approx(_wilson_cc(100, 10, Z05), rel=1e-9)
    assert add_errs(100, 10, 0.05) == pytest.approx(6.6237, abs=1e-3)  # by hand: r = 0.170734 / 1.027055
    assert add_errs(6, 2, 0.25) == pytest.approx(_wilson_cc(6, 2, Z25), rel=1e-9)
    # e == 0: exact base case N * (1 - CF^(1/N)); 0 < e < 1: linear interpolation to e == 1.
    assert add_errs(6, 0, 0.25) == pytest.approx(6 * (1 - 0.25 ** (1 / 6)), rel=1e-12)
    base = 6 * (1 - 0.25 ** (1 / 6))
    assert add_errs(6, 0.5, 0.25) == pytest.approx(base + 0.5 * (add_errs(6, 1, 0.25) - base), rel=1e-12)
    # e + 0.5 >= N: N - e, never negative.
    assert add_errs(10, 9.6, 0.25) == pytest.approx(0.4)
    assert add_errs(10, 10, 0.25) == 0.0
    # J48 stores CF as a Java float.
    assert java_float(0.05) == pytest.approx(0.05, abs=1e-9) and java_float(0.05) != 0.05


def _hand_tree(labels_left, labels_right):
    """A one-split tree on x (left: x <= 0) over the given labels."""
    y = np.array(list(labels_left) + list(labels_right), np.int64)
    X = np.array([[-1.0]] * len(labels_left) + [[1.0]] * len(labels_right), np.float32)
    idx = np.arange(len(y))
    li, ri = idx[: len(labels_left)], idx[len(labels_left) :]
    root = _Node(idx=idx, counts=_counts(y, idx), feature=0, threshold=0.0)
    root.left = _Node(idx=li, counts=_counts(y, li))
    root.right = _Node(idx=ri, counts=_counts(y, ri))
    return root, X, y


def test_noisy_split_is_pruned_to_a_leaf():
    # 24 instances: (7 A, 5 B) | (5 A, 7 B). Training errors 10 < 12, but the pessimistic estimate of
    # the subtree, 2 * (5 + addErrs(12, 5)) = 16.317, exceeds that of a leaf, 12 + addErrs(24, 12) =
    # 16.266, at CF = 0.05 (hand-computed: r = 0.754142 / 1.112731 and 0.833136 / 1.225462).
    root, X, y = _hand_tree([0] * 7 + [1] * 5, [0] * 5 + [1] * 7)
    cf = java_float(0.05)
    leaf = 12 + _wilson_cc(24, 12, Z05)
    subtree = 2 * (5 + _wilson_cc(12, 5, Z05))
    assert leaf == pytest.approx(16.266, abs=1e-3) and subtree == pytest.approx(16.317, abs=1e-3)
    assert estimated_errors(root.counts, cf) == pytest.approx(leaf, rel=1e-6)
    prune(root, X, y, cf)
    assert root.is_leaf


def test_clean_split_is_kept():
    root, X, y = _hand_tree([0] * 40 + [1] * 2, [0] * 2 + [1] * 40)
    # A larger but equally noisy split, (12, 8) | (8, 12), has enough evidence to be kept.
    r2, X2, y2 = _hand_tree([0] * 12 + [1] * 8, [0] * 8 + [1] * 12)  # 25.50 (leaf) > 24.19 + 0.1
    prune(r2, X2, y2, java_float(0.05))
    assert not r2.is_leaf
    prune(root, X, y, java_float(0.05))
    assert not root.is_leaf and root.left.is_leaf and root.right.is_leaf


def test_subtree_raising_replaces_node_by_largest_branch():
    # Root splits on x0 at 0: a small useless left branch (10 instances) and a large right branch whose
    # own split on x1 is clean. Raising the right branch (re-distributing all data by x1) beats both
    # the leaf and the whole subtree, so the root becomes the x1 test with all instances.
    rng = np.random.default_rng(1)
    n_small, n_big = 10, 200
    x1 = np.concatenate([rng.uniform(-1, 1, n_small), rng.uniform(-1, 1, n_big)])
    y = (x1 > 0).astype(np.int64)
    x0 = np.concatenate([-np.ones(n_small), np.ones(n_big)])
    X = np.stack([x0, x1], axis=1).astype(np.float32)
    idx = np.arange(len(y))
    li, ri = idx[:n_small], idx[n_small:]
    root = _Node(idx=idx, counts=_counts(y, idx), feature=0, threshold=0.0)
    root.left = _Node(idx=li, counts=_counts(y, li))
    big = _Node(idx=ri, counts=_counts(y, ri), feature=1, threshold=0.0)
    big.left = _Node(idx=ri[X[ri, 1] <= 0], counts=_counts(y, ri[X[ri, 1] <= 0]))
    big.right = _Node(idx=ri[X[ri, 1] > 0], counts=_counts(y, ri[X[ri, 1] > 0]))
    root.right = big
    prune(root, X, y, java_float(0.05), subtree_raising=True)
    assert root.feature == 1 and root.left.is_leaf and root.right.is_leaf
    assert root.left.counts.sum() + root.right.counts.sum() == len(y)  # all instances re-distributed
    assert root.left.counts[1] == 0 and root.right.counts[0] == 0


def test_fit_prunes_noise_and_keeps_signal():
    rng = np.random.default_rng(0)
    n = 20000
    X = rng.random((n, 3)).astype(np.float32)
    y = (X[:, 0] > 0.5).astype(np.int64)
    flip = rng.random(n) < 0.05
    y[flip] = 1 - y[flip]
    tree = J48Tree(min_leaf=500, feature_ids=[4, 5, 6]).fit(X, y)
    # Grown tree splits the noise further; J48 collapse + pruning leave the one real test.
    assert tree.n_leaves_grown_ > 2
    assert tree.n_leaves_ == 2
    assert tree.used_feature_ids() == [4]
    assert abs(float(tree.tree_.threshold[0]) - 0.5) < 0.02
    # Threshold is a training value (J48 split point), float32 exact.
    assert np.float32(tree.tree_.threshold[0]) in set(X[:, 0].tolist())
    acc = (tree.predict(X) == y).mean()
    assert acc > 0.94
    p = tree.predict_proba(X)
    assert p.shape == (n, 2) and np.allclose(p.sum(1), 1)
    # Leaf uncertainty is the minority proportion, about the flip rate.
    assert 0.03 < tree.leaf_uncertainty_[tree.tree_.feature < 0].max() < 0.07


def test_fit_is_deterministic():
    rng = np.random.default_rng(3)
    X = rng.random((8000, 4)).astype(np.float32)
    y = ((X[:, 0] + X[:, 1] ** 2 + 0.2 * rng.standard_normal(8000)) > 0.8).astype(np.int64)
    a = J48Tree(min_leaf=200, random_state=5).fit(X, y).to_json()
    b = J48Tree(min_leaf=200, random_state=5).fit(X, y).to_json()
    assert a == b


def test_raising_tie_goes_to_the_right_branch():
    # Both branches hold 100 instances: WEKA's maxBag (Utils.grOrEq) picks the right one, whose clean
    # x1 test, raised over all 200 instances, beats keeping the useless x0 split.
    rng = np.random.default_rng(2)
    x1 = rng.uniform(-1, 1, 200)
    y = (x1 > 0).astype(np.int64)
    x0 = np.r_[-np.ones(100), np.ones(100)]
    X = np.stack([x0, x1], axis=1).astype(np.float32)
    idx = np.arange(200)
    li, ri = idx[:100], idx[100:]
    root = _Node(idx=idx, counts=_counts(y, idx), feature=0, threshold=0.0)
    root.left = _Node(idx=li, counts=_counts(y, li))
    right = _Node(idx=ri, counts=_counts(y, ri), feature=1, threshold=0.0)
    rl, rr = ri[X[ri, 1] <= 0], ri[X[ri, 1] > 0]
    right.left, right.right = _Node(idx=rl, counts=_counts(y, rl)), _Node(idx=rr, counts=_counts(y, rr))
    root.right = right
    prune(root, X, y, java_float(0.05))
    assert root.feature == 1 and root.left.counts.sum() + root.right.counts.sum() == 200
