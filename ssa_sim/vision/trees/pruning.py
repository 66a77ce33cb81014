"""WEKA J48's post-processing of a grown tree, ported: collapse and pessimistic (error-based) pruning.

`collapse()`: a subtree whose training errors are not smaller than the node's own errors is replaced by
a leaf (J48's `C45PruneableClassifierTree.collapse`). `prune()`: error-based pruning at confidence C, a
port of `C45PruneableClassifierTree.prune` with WEKA's `Stats.addErrs` upper-confidence estimate: subtree
replacement AND subtree raising (the largest branch may replace the node, after which the node's training
instances are re-distributed down the raised branch), with WEKA's `+0.1` slack and `Utils.smOrEq`
tolerance. The nodes are mutable `_Node`s; `_flatten` turns the result into a FlatTree.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.stats import norm

from ssa_sim.vision.trees.flat import FlatTree

log = logging.getLogger(__name__)

_SMALL = 1e-6  # weka.core.Utils.SMALL


# --------------------------------------------------------------------------------------------------
# WEKA's pessimistic error estimate
# --------------------------------------------------------------------------------------------------
def java_float(x: float) -> float:
    """The double value of a Java `float` literal (J48 stores the confidence as a float)."""
    return float(np.float32(x))


def add_errs(n: float, e: float, cf: float) -> float:
    """Port of `weka.core.Stats.addErrs(N, e, CF)`: extra errors on top of `e` observed in `n` instances.

    The upper limit of the binomial confidence interval at level `cf` (normal approximation with
    continuity correction; exact base case for e == 0 and linear interpolation for 0 < e < 1).
    `cf` is used as given: pass `java_float(0.05)` to reproduce J48's float arithmetic.
    """
    if cf > 0.5:
        log.warning("confidence value for pruning too high; error estimate not modified")
        return 0.0
    if e < 1:
        base = n * (1.0 - math.pow(cf, 1.0 / n))
        if e == 0:
            return base
        return base + e * (add_errs(n, 1.0, cf) - base)
    if e + 0.5 >= n:
        return max(n - e, 0.0)
    z = float(norm.ppf(1.0 - cf))
    f = (e + 0.5) / n
    r = (f + (z * z) / (2 * n) + z * math.sqrt((f / n) - (f * f / n) + (z * z / (4 * n * n)))) / (
        1 + (z * z) / n
    )
    return (r * n) - e


def estimated_errors(counts: np.ndarray, cf: float) -> float:
    """`getEstimatedErrorsForDistribution`: observed errors of a leaf plus `add_errs`."""
    total = float(np.sum(counts))
    if abs(total) < _SMALL:
        return 0.0
    incorrect = total - float(np.max(counts))
    return incorrect + add_errs(total, incorrect, cf)


def _sm_or_eq(a: float, b: float) -> bool:
    """weka.core.Utils.smOrEq."""
    return (a - b < _SMALL) or (a <= b)


# --------------------------------------------------------------------------------------------------
# Mutable node tree used while pruning
# --------------------------------------------------------------------------------------------------
@dataclass
class _Node:
    idx: np.ndarray  # indices of the training instances reaching this node
    counts: np.ndarray  # (2,) class counts of those instances
    feature: int = -1  # column of X, -1 for a leaf
    threshold: float = math.nan  # float32-representable; left branch is x <= threshold
    left: _Node | None = None
    right: _Node | None = None
    children: list = field(default_factory=list)

    @property
    def is_leaf(self) -> bool:
        return self.feature < 0

    def make_leaf(self) -> None:
        self.feature, self.threshold, self.left, self.right = -1, math.nan, None, None


def _counts(y: np.ndarray, idx: np.ndarray) -> np.ndarray:
    return np.bincount(y[idx], minlength=2).astype(np.float64)[:2]


def _split(X: np.ndarray, node: _Node, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    go_left = X[idx, node.feature] <= np.float32(node.threshold)
    return idx[go_left], idx[~go_left]


def _from_sklearn(clf: Any, X: np.ndarray, y: np.ndarray) -> _Node:
    """Convert a fitted sklearn tree into `_Node`s, moving split points to J48's data values."""
    t = clf.tree_

    def build(k: int, idx: np.ndarray) -> _Node:
        node = _Node(idx=idx, counts=_counts(y, idx))
        if t.children_left[k] < 0 or idx.size == 0:
            return node
        f = int(t.feature[k])
        col = X[idx, f].astype(np.float64)
        left_mask = col <= float(t.threshold[k])
        if not left_mask.any() or left_mask.all():
            return node
        # J48: the split point is the largest training value on the left side; no training value lies
        # between it and sklearn's mid-point, so routing is unchanged.
        node.feature = f
        node.threshold = float(np.max(X[idx[left_mask], f]))
        node.left = build(int(t.children_left[k]), idx[left_mask])
        node.right = build(int(t.children_right[k]), idx[~left_mask])
        return node

    return build(0, np.arange(X.shape[0]))


def _training_errors(node: _Node) -> float:
    if node.is_leaf:
        return float(node.counts.sum() - node.counts.max())
    return _training_errors(node.left) + _training_errors(node.right)


def collapse(node: _Node) -> None:
    """J48 `collapse()`: drop subtrees that do not reduce the training error."""
    if node.is_leaf:
        return
    errors_subtree = _training_errors(node)
    errors_tree = float(node.counts.sum() - node.counts.max())
    if errors_subtree >= errors_tree - 1e-3:
        node.make_leaf()
    else:
        collapse(node.left)
        collapse(node.right)


def _subtree_estimated_errors(node: _Node, cf: float) -> float:
    if node.is_leaf:
        return estimated_errors(node.counts, cf)
    return _subtree_estimated_errors(node.left, cf) + _subtree_estimated_errors(node.right, cf)


def _branch_estimated_errors(node: _Node, X: np.ndarray, y: np.ndarray, idx: np.ndarray, cf: float) -> float:
    """`getEstimatedErrorsForBranch(data)`: errors of the subtree if `idx` were sent down it."""
    if node.is_leaf:
        return estimated_errors(_counts(y, idx), cf)
    li, ri = _split(X, node, idx)
    return _branch_estimated_errors(node.left, X, y, li, cf) + _branch_estimated_errors(
        node.right, X, y, ri, cf
    )


def _new_distribution(node: _Node, X: np.ndarray, y: np.ndarray, idx: np.ndarray) -> None:
    node.idx, node.counts = idx, _counts(y, idx)
    if not node.is_leaf:
        li, ri = _split(X, node, idx)
        _new_distribution(node.left, X, y, li)
        _new_distribution(node.right, X, y, ri)


def prune(node: _Node, X: np.ndarray, y: np.ndarray, cf: float, subtree_raising: bool = True) -> None:
    """Port of J48's `C45PruneableClassifierTree.prune()` (binary numeric splits)."""
    if node.is_leaf:
        return
    prune(node.left, X, y, cf, subtree_raising)
    prune(node.right, X, y, cf, subtree_raising)
    # Distribution.maxBag(): the bag with the most instances; WEKA compares with Utils.grOrEq, so a tie
    # (within SMALL) goes to the last bag, the right one.
    n_left, n_right = float(node.left.counts.sum()), float(node.right.counts.sum())
    largest = node.right if (n_left - n_right < _SMALL or n_right >= n_left) else node.left
    if subtree_raising:
        errors_largest = _branch_estimated_errors(largest, X, y, node.idx, cf)
    else:
        errors_largest = math.inf
    errors_leaf = estimated_errors(node.counts, cf)
    errors_tree = _subtree_estimated_errors(node, cf)
    if _sm_or_eq(errors_leaf, errors_tree + 0.1) and _sm_or_eq(errors_leaf, errors_largest + 0.1):
        node.make_leaf()
        return
    if _sm_or_eq(errors_largest, errors_tree + 0.1):
        # Subtree raising: the largest branch takes this node's place and all of this node's
        # training instances are re-distributed down it; then prune again.
        node.feature, node.threshold = largest.feature, largest.threshold
        node.left, node.right = largest.left, largest.right
        _new_distribution(node, X, y, node.idx)
        prune(node, X, y, cf, subtree_raising)


def _flatten(root: _Node) -> FlatTree:
    feat, thr, left, right, counts = [], [], [], [], []

    def visit(node: _Node) -> int:
        k = len(feat)
        feat.append(node.feature)
        thr.append(node.threshold if not node.is_leaf else 0.0)
        left.append(-1)
        right.append(-1)
        counts.append(node.counts.copy())
        if not node.is_leaf:
            left[k] = visit(node.left)
            right[k] = visit(node.right)
        return k

    visit(root)
    return FlatTree(
        feature=np.asarray(feat, np.int64),
        threshold=np.asarray(thr, np.float32),
        left=np.asarray(left, np.int64),
        right=np.asarray(right, np.int64),
        counts=np.asarray(counts, np.float64).reshape(-1, 2),
    )
