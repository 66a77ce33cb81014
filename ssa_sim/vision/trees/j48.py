"""J48-style (C4.5) decision trees for sky / not-sky pixel classification.

Growing is done by scikit-learn (`DecisionTreeClassifier(criterion="entropy", min_samples_leaf=M)`);
the grown tree is then post-processed as WEKA's J48 does it:

1. split points are moved to the largest training value not above sklearn's mid-point (J48's
   `setSplitPoint`), so every threshold is a float32 value that appears in the training data and
   `x <= t` means the same in float32 (numpy, C) and float64;
2. `collapse()` and 3. error-based (pessimistic) pruning at confidence C (default 0.05), as WEKA's
   `C45PruneableClassifierTree` does them (pruning.py).

What is NOT J48: the split criterion is plain information gain (sklearn), not C4.5's gain ratio with the
MDL penalty for numeric attributes, so the grown (unpruned) tree can differ from J48's.

Class 0 = not sky, class 1 = sky. Leaves keep their training class counts; the minority proportion is
the classification's uncertainty (paper section 3.1).

Serialisation: small versioned JSON (`to_json`; model_file.load_tree reads it back); a missing or
malformed file raises `ssa_sim.errors.ModelFileError` naming the file and the field.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np

from ssa_sim.vision.trees.flat import FlatTree, apply_flat, shifted_thresholds
from ssa_sim.vision.trees.pruning import _flatten, _from_sklearn, collapse, java_float, prune

log = logging.getLogger(__name__)

FORMAT = "ssa_sim-tree"
VERSION = 1
CLASSES = ("not_sky", "sky")


class J48Tree:
    """C4.5/J48-style tree: sklearn entropy growing + J48 collapse and pessimistic pruning.

    Parameters are stored unchanged (sklearn convention); learned attributes end in `_`.
    `feature_ids` are the feature numbers (1..34 the paper's, 35..70 the flight features) of the columns of X.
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
