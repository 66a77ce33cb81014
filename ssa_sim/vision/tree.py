"""J48-style (C4.5) decision trees for sky / not-sky pixel classification.

Growing is done by scikit-learn (`DecisionTreeClassifier(criterion="entropy", min_samples_leaf=M)`);
the grown tree is then post-processed as WEKA's J48 does it:

1. split points are moved to the largest training value not above sklearn's mid-point (J48's
   `setSplitPoint`), so every threshold is a float32 value that appears in the training data and
   `x <= t` means the same in float32 (numpy, C) and float64;
2. `collapse()`: a subtree whose training errors are not smaller than the node's own errors is replaced
   by a leaf (J48's `C45PruneableClassifierTree.collapse`);
3. error-based (pessimistic) pruning at confidence C (default 0.05), a port of
   `C45PruneableClassifierTree.prune` with WEKA's `Stats.addErrs` upper-confidence estimate: subtree
   replacement AND subtree raising (the largest branch may replace the node, after which the node's
   training instances are re-distributed down the raised branch), with WEKA's `+0.1` slack and
   `Utils.smOrEq` tolerance.

What is NOT J48: the split criterion is plain information gain (sklearn), not C4.5's gain ratio with the
MDL penalty for numeric attributes, so the grown (unpruned) tree can differ from J48's.

Class 0 = not sky, class 1 = sky. Leaves keep their training class counts; the minority proportion is
the classification's uncertainty (paper section 3.1).

Serialisation: small versioned JSON (`to_json` / `load_tree`); a missing or malformed file raises
`ssa_sim.errors.ModelFileError` naming the file and the field.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import norm

from ssa_sim.errors import ModelFileError
from ssa_sim.vision.features import FEATURE_NAMES

log = logging.getLogger(__name__)

FORMAT = "ssa_sim-tree"
VERSION = 1
CLASSES = ("not_sky", "sky")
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


# --------------------------------------------------------------------------------------------------
# Flat representation
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FlatTree:
    """Preorder arrays of a binary tree. Leaves have feature == -1 and left == right == -1.

    `feature` indexes the columns of X (the model's `features` list); `threshold` float32, left branch
    is `x <= threshold`; `counts` (n_nodes, 2) training class counts (not sky, sky).
    """

    feature: np.ndarray
    threshold: np.ndarray
    left: np.ndarray
    right: np.ndarray
    counts: np.ndarray

    @property
    def n_nodes(self) -> int:
        return int(self.feature.size)

    @property
    def is_leaf(self) -> np.ndarray:
        return self.feature < 0

    def depth(self) -> int:
        def d(k: int) -> int:
            return 0 if self.feature[k] < 0 else 1 + max(d(self.left[k]), d(self.right[k]))

        return d(0)

    def leaf_values(self) -> tuple[np.ndarray, np.ndarray]:
        """Per node: predicted class (uint8) and uncertainty (float32, minority proportion).

        An empty leaf (possible after subtree raising) inherits its parent's distribution, as J48 does.
        """
        n = self.n_nodes
        parent = np.full(n, -1)
        for k in range(n):
            if self.feature[k] >= 0:
                parent[self.left[k]] = k
                parent[self.right[k]] = k
        cls = np.zeros(n, np.uint8)
        unc = np.zeros(n, np.float32)
        for k in range(n):
            c = self.counts[k]
            j = k
            while c.sum() <= 0 and parent[j] >= 0:
                j = parent[j]
                c = self.counts[j]
            tot = c.sum()
            cls[k] = 1 if c[1] > c[0] else 0  # ties to the first class, as WEKA's maxIndex
            unc[k] = np.float32(c.min() / tot) if tot > 0 else np.float32(0.5)
        return cls, unc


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


def apply_flat(tree: FlatTree, X: np.ndarray, threshold: np.ndarray | None = None) -> np.ndarray:
    """Leaf node index reached by each row of X (n, k) float32; optional replacement thresholds."""
    thr = tree.threshold if threshold is None else np.asarray(threshold, np.float32)
    X = np.asarray(X, np.float32)
    out = np.zeros(X.shape[0], np.int64)
    stack = [(0, np.arange(X.shape[0]))]
    while stack:
        k, idx = stack.pop()
        if idx.size == 0:
            continue
        if tree.feature[k] < 0:
            out[idx] = k
            continue
        go_left = X[idx, tree.feature[k]] <= thr[k]
        stack.append((int(tree.left[k]), idx[go_left]))
        stack.append((int(tree.right[k]), idx[~go_left]))
    return out


def sky_side_sign(tree: FlatTree) -> np.ndarray:
    """Per internal node: +1 if the left (<=) branch holds the larger sky proportion, else -1 (0 leaves).

    Threshold shift convention (paper section 3.3): `t' = t - m * sign * sigma`, so m > 0 shrinks the
    sky-rich side of every test: higher precision, lower recall; m < 0 the opposite.
    """
    sign = np.zeros(tree.n_nodes, np.int8)
    for k in range(tree.n_nodes):
        if tree.feature[k] < 0:
            continue
        cl, cr = tree.counts[tree.left[k]], tree.counts[tree.right[k]]
        pl = cl[1] / cl.sum() if cl.sum() > 0 else 0.0
        pr = cr[1] / cr.sum() if cr.sum() > 0 else 0.0
        sign[k] = 1 if pl >= pr else -1
    return sign


def shifted_thresholds(tree: FlatTree, sigma: np.ndarray, m: float) -> np.ndarray:
    """Thresholds shifted by m * sigma(feature) toward precision for m > 0 (see `sky_side_sign`)."""
    thr = tree.threshold.astype(np.float64).copy()
    sign = sky_side_sign(tree)
    inner = tree.feature >= 0
    thr[inner] -= m * sign[inner] * np.asarray(sigma, np.float64)[tree.feature[inner]]
    return thr.astype(np.float32)


# --------------------------------------------------------------------------------------------------
# Estimator
# --------------------------------------------------------------------------------------------------
class J48Tree:
    """C4.5/J48-style tree: sklearn entropy growing + J48 collapse and pessimistic pruning.

    Parameters are stored unchanged (sklearn convention); learned attributes end in `_`.
    `feature_ids` are the feature numbers (1..34 the paper's, 35..59 flight_features.py) of the columns of X.
    """

    def __init__(
        self,
        confidence: float = 0.05,
        min_leaf: int = 2000,
        feature_ids: list[int] | tuple[int, ...] | None = None,
        subtree_raising: bool = True,
        collapse: bool = True,
        random_state: int = 0,
    ):
        self.confidence = confidence
        self.min_leaf = min_leaf
        self.feature_ids = feature_ids
        self.subtree_raising = subtree_raising
        self.collapse = collapse
        self.random_state = random_state

    # -- learning ------------------------------------------------------------------------------
    def fit(self, X: np.ndarray, y: np.ndarray) -> J48Tree:
        """X (n, k) float (stored as float32), y (n,) in {0 = not sky, 1 = sky}."""
        from sklearn.tree import DecisionTreeClassifier

        X = np.ascontiguousarray(X, dtype=np.float32)
        y = np.asarray(y).astype(np.int64).ravel()
        if X.ndim != 2 or X.shape[0] != y.shape[0]:
            raise ValueError(f"X must be (n, k) and y (n,); got {X.shape} and {y.shape}")
        if not np.all((y == 0) | (y == 1)):
            raise ValueError("y must contain only 0 (not sky) and 1 (sky)")
        ids = list(self.feature_ids) if self.feature_ids is not None else list(range(1, X.shape[1] + 1))
        if len(ids) != X.shape[1]:
            raise ValueError(f"{len(ids)} feature_ids for {X.shape[1]} columns")
        clf = DecisionTreeClassifier(
            criterion="entropy", min_samples_leaf=int(self.min_leaf), random_state=int(self.random_state)
        )
        clf.fit(X, y)
        root = _from_sklearn(clf, X, y)
        self.n_leaves_grown_ = int(clf.get_n_leaves())
        if self.collapse:
            collapse(root)
        prune(root, X, y, java_float(self.confidence), self.subtree_raising)
        self.tree_ = _flatten(root)
        self.feature_ids_ = ids
        self.feature_sigma_ = X.astype(np.float64).std(axis=0)
        self.n_samples_ = int(X.shape[0])
        self.class_counts_ = np.bincount(y, minlength=2).astype(np.int64)
        self._cache()
        log.info(
            "J48 tree: %d leaves grown, %d after pruning, depth %d",
            self.n_leaves_grown_,
            self.n_leaves_,
            self.tree_.depth(),
        )
        return self

    @classmethod
    def gated(cls, col: int, threshold: float, below: J48Tree, above: J48Tree, X: np.ndarray) -> J48Tree:
        """One tree: a root test `x[col] <= threshold` with `below` left and `above` right (both learned
        on the same feature columns); X, the rows both learned on, gives the threshold-shift sigmas."""
        if below.feature_ids_ != above.feature_ids_:
            raise ValueError("the two sides of a gate must have the same feature columns")
        a, b = below.tree_, above.tree_
        off = a.n_nodes + 1

        def kids(t: FlatTree, shift: int) -> np.ndarray:
            return np.where(t.feature < 0, -1, t.left + shift), np.where(t.feature < 0, -1, t.right + shift)

        (al, ar), (bl, br) = kids(a, 1), kids(b, off)
        t = cls(below.confidence, below.min_leaf, below.feature_ids_, below.subtree_raising, below.collapse,
                below.random_state)  # fmt: skip
        t.tree_ = FlatTree(
            feature=np.concatenate([[col], a.feature, b.feature]).astype(np.int64),
            threshold=np.concatenate([[np.float32(threshold)], a.threshold, b.threshold]).astype(np.float32),
            left=np.concatenate([[1], al, bl]).astype(np.int64),
            right=np.concatenate([[off], ar, br]).astype(np.int64),
            counts=np.concatenate([[a.counts[0] + b.counts[0]], a.counts, b.counts]),
        )
        t.feature_ids_ = list(below.feature_ids_)
        t.feature_sigma_ = np.asarray(X, np.float64).std(axis=0)
        t.n_samples_ = below.n_samples_ + above.n_samples_
        t.class_counts_ = below.class_counts_ + above.class_counts_
        t.n_leaves_grown_ = below.n_leaves_grown_ + above.n_leaves_grown_
        t._cache()
        return t

    def _cache(self) -> None:
        self.leaf_class_, self.leaf_uncertainty_ = self.tree_.leaf_values()
        self.n_leaves_ = int(self.tree_.is_leaf.sum())

    # -- inference -----------------------------------------------------------------------------
    def apply(self, X: np.ndarray, m: float = 0.0) -> np.ndarray:
        thr = None if m == 0.0 else shifted_thresholds(self.tree_, self.feature_sigma_, m)
        return apply_flat(self.tree_, X, thr)

    def predict(self, X: np.ndarray, m: float = 0.0) -> np.ndarray:
        """Class per row (uint8: 1 = sky); m shifts thresholds (m > 0: more precision, less recall)."""
        return self.leaf_class_[self.apply(X, m)]

    def predict_proba(self, X: np.ndarray, m: float = 0.0) -> np.ndarray:
        """(n, 2) leaf class proportions (not sky, sky)."""
        c = self.tree_.counts[self.apply(X, m)]
        tot = c.sum(axis=1, keepdims=True)
        return np.where(tot > 0, c / np.maximum(tot, 1), 0.5)

    # -- description ---------------------------------------------------------------------------
    def used_feature_ids(self) -> list[int]:
        """Paper feature numbers tested anywhere in the tree, sorted."""
        cols = sorted(set(int(f) for f in self.tree_.feature if f >= 0))
        return [self.feature_ids_[c] for c in cols]

    def to_dict(
        self, name: str = "", feature_names: list[str] | None = None, training: dict | None = None
    ) -> dict:
        t = self.tree_
        nodes = []
        for k in range(t.n_nodes):
            counts = [int(round(c)) for c in t.counts[k]]
            if t.feature[k] < 0:
                nodes.append({"counts": counts})
            else:
                nodes.append(
                    {
                        "feature": int(self.feature_ids_[t.feature[k]]),
                        "threshold": float(t.threshold[k]),  # exact double of the float32 value
                        "left": int(t.left[k]),
                        "right": int(t.right[k]),
                        "counts": counts,
                    }
                )
        return {
            "format": FORMAT,
            "version": VERSION,
            "name": name,
            "classes": list(CLASSES),
            "features": [int(i) for i in self.feature_ids_],
            "feature_names": list(feature_names)
            if feature_names is not None
            else [str(i) for i in self.feature_ids_],
            "feature_sigma": [float(s) for s in self.feature_sigma_],
            # Shipped operating point: thresholds shifted by operating_m * sigma (m > 0: precision).
            "operating_m": float(getattr(self, "operating_m_", 0.0)),
            "nodes": nodes,
            "training": {
                **getattr(self, "training_", {}),
                "confidence": self.confidence,
                "min_leaf": self.min_leaf,
                "subtree_raising": self.subtree_raising,
                "collapse": self.collapse,
                "random_state": self.random_state,
                "n_samples": self.n_samples_,
                "class_counts": [int(c) for c in self.class_counts_],
                "n_leaves_grown": self.n_leaves_grown_,
                "n_leaves": self.n_leaves_,
                "depth": self.tree_.depth(),
                **(training or {}),
            },
        }

    def to_json(self, **kw: Any) -> str:
        return json.dumps(self.to_dict(**kw), indent=1)

    def save(self, path: str | Path, **kw: Any) -> None:
        from ssa_sim.atomic import write_text

        write_text(path, self.to_json(**kw) + "\n")

    def describe(self) -> str:
        """Text drawing of the tree in WEKA's style (paper feature numbers)."""
        t = self.tree_
        lines: list[str] = []

        def visit(k: int, depth: int) -> None:
            f = self.feature_ids_[t.feature[k]]
            for op, child in (("<=", t.left[k]), (">", t.right[k])):
                head = "|   " * depth + f"f{f} {op} {float(t.threshold[k]):.6g}"
                if t.feature[child] < 0:
                    c = t.counts[child]
                    lines.append(f"{head}: {CLASSES[self.leaf_class_[child]]} ({c[0]:.0f}/{c[1]:.0f})")
                else:
                    lines.append(head)
                    visit(int(child), depth + 1)

        if t.feature[0] < 0:
            return f": {CLASSES[self.leaf_class_[0]]}"
        visit(0, 0)
        return "\n".join(lines)


# --------------------------------------------------------------------------------------------------
# Loading with validation
# --------------------------------------------------------------------------------------------------
def _need(cond: bool, source: Any, fld: str, msg: str) -> None:
    if not cond:
        raise ModelFileError(source, fld, msg)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_num(v: Any) -> bool:
    return (isinstance(v, (int, float)) and not isinstance(v, bool)) and math.isfinite(v)


def tree_from_dict(data: Any, source: str | Path = "<model>") -> J48Tree:
    """Validate a model dict (the JSON layout of `J48Tree.to_dict`) and rebuild the estimator."""
    _need(isinstance(data, dict), source, "(top level)", "expected a JSON object")
    _need(data.get("format") == FORMAT, source, "format", f"expected {FORMAT!r}, got {data.get('format')!r}")
    _need("version" in data, source, "version", "required key is missing")
    _need(
        data["version"] == VERSION,
        source,
        "version",
        f"unsupported version {data['version']!r} (expected {VERSION})",
    )
    for key in ("features", "nodes", "feature_sigma"):
        _need(key in data, source, key, "required key is missing")
    feats = data["features"]
    _need(isinstance(feats, list) and len(feats) > 0, source, "features", "expected a non-empty list")
    for i, f in enumerate(feats):
        _need(
            _is_int(f) and f in FEATURE_NAMES,
            source,
            f"features[{i}]",
            f"unknown feature {f!r} (known: 1..{max(FEATURE_NAMES)})",
        )
    _need(len(set(feats)) == len(feats), source, "features", "duplicate feature numbers")
    sig = data["feature_sigma"]
    _need(
        isinstance(sig, list) and len(sig) == len(feats),
        source,
        "feature_sigma",
        "expected one number per feature",
    )
    for i, s in enumerate(sig):
        _need(
            _is_num(s) and s >= 0, source, f"feature_sigma[{i}]", f"expected a finite number >= 0, got {s!r}"
        )
    names = data.get("feature_names", [str(f) for f in feats])
    _need(
        isinstance(names, list) and len(names) == len(feats),
        source,
        "feature_names",
        "expected one name per feature",
    )
    known = set(FEATURE_NAMES.values())
    for i, (f, nm) in enumerate(zip(feats, names, strict=True)):
        _need(isinstance(nm, str), source, f"feature_names[{i}]", f"expected a string, got {nm!r}")
        # Another feature's name for this number: the file was written for a different feature numbering.
        _need(
            nm not in known or nm == FEATURE_NAMES[f],
            source,
            f"feature_names[{i}]",
            f"{nm!r} is not feature {f} ({FEATURE_NAMES[f]!r})",
        )
    nodes = data["nodes"]
    _need(isinstance(nodes, list) and len(nodes) > 0, source, "nodes", "expected a non-empty list")
    n = len(nodes)
    col_of = {f: i for i, f in enumerate(feats)}
    feature = np.full(n, -1, np.int64)
    thr = np.zeros(n, np.float32)
    left = np.full(n, -1, np.int64)
    right = np.full(n, -1, np.int64)
    counts = np.zeros((n, 2), np.float64)
    for k, nd in enumerate(nodes):
        where = f"nodes[{k}]"
        _need(isinstance(nd, dict), source, where, "expected an object")
        _need("counts" in nd, source, f"{where}.counts", "required key is missing")
        c = nd["counts"]
        _need(
            isinstance(c, list) and len(c) == 2 and all(_is_num(v) and v >= 0 for v in c),
            source,
            f"{where}.counts",
            f"expected two counts >= 0, got {c!r}",
        )
        counts[k] = c
        inner = [key in nd for key in ("feature", "threshold", "left", "right")]
        if not any(inner):
            continue
        for key, present in zip(("feature", "threshold", "left", "right"), inner, strict=True):
            _need(present, source, f"{where}.{key}", "required key is missing (internal node)")
        _need(
            nd["feature"] in col_of and _is_int(nd["feature"]),
            source,
            f"{where}.feature",
            f"{nd['feature']!r} is not in 'features'",
        )
        _need(
            _is_num(nd["threshold"]),
            source,
            f"{where}.threshold",
            f"expected a finite number, got {nd['threshold']!r}",
        )
        for key in ("left", "right"):
            v = nd[key]
            _need(
                _is_int(v) and k < v < n,
                source,
                f"{where}.{key}",
                f"expected a node index in ({k}, {n}), got {v!r}",
            )
        feature[k] = col_of[nd["feature"]]
        thr[k] = np.float32(nd["threshold"])
        left[k], right[k] = nd["left"], nd["right"]
    # Every node but the root must have exactly one parent (a tree, no sharing, nothing unreachable).
    seen = np.zeros(n, np.int64)
    for k in range(n):
        if feature[k] >= 0:
            seen[left[k]] += 1
            seen[right[k]] += 1
    bad = [k for k in range(1, n) if seen[k] != 1]
    _need(
        not bad, source, f"nodes[{bad[0] if bad else 0}]", "node is unreachable or has more than one parent"
    )
    op_m = data.get("operating_m", 0.0)
    _need(
        _is_num(op_m) and -5.0 <= op_m <= 5.0,
        source,
        "operating_m",
        f"expected a number in [-5, 5], got {op_m!r}",
    )
    est = J48Tree(feature_ids=list(feats))
    est.operating_m_ = float(op_m)
    tr = data.get("training", {})
    _need(isinstance(tr, dict), source, "training", "expected an object")
    for key in ("confidence", "min_leaf", "random_state"):
        if key in tr:
            setattr(est, key, tr[key])
    est.tree_ = FlatTree(feature, thr, left, right, counts)
    est.feature_ids_ = list(feats)
    est.feature_sigma_ = np.asarray(sig, np.float64)
    est.feature_names_ = list(names)
    est.name_ = str(data.get("name", ""))
    est.training_ = dict(tr)
    est.n_samples_ = int(tr.get("n_samples", 0)) if _is_int(tr.get("n_samples", 0)) else 0
    est.n_leaves_grown_ = tr.get("n_leaves_grown")
    cc = tr.get("class_counts", [0, 0])
    est.class_counts_ = np.asarray(cc if isinstance(cc, list) and len(cc) == 2 else [0, 0], np.int64)
    for key in ("subtree_raising", "collapse"):
        if isinstance(tr.get(key), bool):
            setattr(est, key, tr[key])
    est._cache()
    return est


def load_tree(path: str | Path) -> J48Tree:
    """Read and validate a JSON model file; problems raise ModelFileError(path, field, message)."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(path, None, "model file not found")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ModelFileError(path, None, "not a UTF-8 text file") from None
    except json.JSONDecodeError as exc:
        raise ModelFileError(
            path, f"line {exc.lineno}, column {exc.colno}", f"invalid JSON: {exc.msg}"
        ) from None
    return tree_from_dict(data, path)


def write_arff(
    path: str | Path, X: np.ndarray, y: np.ndarray, names: list[str], relation: str = "sky"
) -> None:
    """WEKA ARFF file of samples X (n, k) and labels y (0 not sky, 1 sky), for cross-checks with J48.

    Values are written with 9 significant digits, enough to round-trip float32 exactly.
    """
    from ssa_sim.atomic import write_text

    lines = [f"@relation {relation}", ""]
    lines += [f"@attribute {n} numeric" for n in names]
    lines += ["@attribute class {not_sky,sky}", "", "@data"]
    cls = np.asarray(CLASSES)[np.asarray(y, np.int64)]
    X = np.asarray(X, np.float32)
    for row, c in zip(X, cls, strict=True):
        lines.append(",".join(f"{float(v):.9g}" for v in row) + f",{c}")
    write_text(path, "\n".join(lines) + "\n")
