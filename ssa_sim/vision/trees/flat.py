"""A binary tree as preorder arrays (FlatTree), its walk over feature rows and the threshold shift."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
