"""Whole-image sky segmentation with a trained J48-style tree.

`segment(rgb)` computes only the features the tree tests (features/compute.py) and walks the tree
for every pixel at once. The walk uses scikit-learn's compiled tree (`sklearn.tree._tree.Tree.apply`,
rebuilt from our JSON nodes; comparisons `float32(x) <= float32 threshold`, done in double, are exact),
with a pure-numpy fallback (`apply_flat`) used if that private sklearn structure ever changes.

Threshold shift for precision-recall curves (paper section 3.3): `Segmenter(tree, m=...)` moves every
node's threshold by m * sigma(feature) (sigma from the training set, stored in the JSON) so that the
sky-rich side of each test shrinks for m > 0: **m > 0 moves toward precision (fewer sky pixels), m < 0
toward recall**; m = 0 is the tree as learned. Each shipped model also stores an operating point
`operating_m`, chosen by `train-tree` on validation folds of the training data (never the test
splits); `load_segmenter(name)` uses it, `load_segmenter(name, m=0.0)` gives the learned tree.
"""

from __future__ import annotations

import logging
from importlib import resources
from pathlib import Path

import cv2
import numpy as np

from ssa_sim.errors import InputError, ModelFileError
from ssa_sim.vision.features.compute import check_rgb, compute_features
from ssa_sim.vision.features.frame import Frame
from ssa_sim.vision.features.spec import (
    OTSU_ABOVE,
    OTSU_ETA,
    OTSU_HORIZON,
    OTSU_MEANS,
    OTSU_REL,
    OTSU_STRAIGHT,
)
from ssa_sim.vision.features.thresholds import threshold_test
from ssa_sim.vision.trees.flat import FlatTree, apply_flat, shifted_thresholds
from ssa_sim.vision.trees.j48 import J48Tree
from ssa_sim.vision.trees.model_file import load_tree

log = logging.getLogger(__name__)

PAPER_MODEL_NAMES = ("hsv_tree", "full_tree", "tree_without_y", "bf_tree")
FLIGHT_MODEL_NAMES = ("flight_tree", "flight_bf_tree")  # issue #11: trained with UAV frames, features 35+
MODEL_NAMES = PAPER_MODEL_NAMES + FLIGHT_MODEL_NAMES
DEFAULT_MODEL = "bf_tree"
#: short aliases accepted on the command line (`--tree bf`)
ALIASES = {
    "hsv": "hsv_tree",
    "full": "full_tree",
    "noy": "tree_without_y",
    "without_y": "tree_without_y",
    "bf": "bf_tree",
    "flight": "flight_tree",
    "flight_bf": "flight_bf_tree",
}


def model_path(name: str) -> Path:
    """Path of a shipped model (package data ssa_sim/vision/models/<name>.json)."""
    name = ALIASES.get(name, name)
    if name not in MODEL_NAMES:
        raise ModelFileError(None, "tree", f"unknown tree {name!r}; expected one of {', '.join(MODEL_NAMES)}")
    return Path(str(resources.files("ssa_sim.vision") / "models" / f"{name}.json"))


def _sklearn_tree(tree: FlatTree, cols: np.ndarray, threshold: np.ndarray, n_features: int):
    """Rebuild a compiled sklearn Tree whose feature indices are `cols[tree.feature]`; None if unavailable."""
    try:
        from sklearn.tree._tree import NODE_DTYPE, Tree
    except ImportError:  # pragma: no cover - sklearn internals moved
        return None
    n = tree.n_nodes
    leaf = tree.feature < 0
    nodes = np.zeros(n, dtype=NODE_DTYPE)
    names = NODE_DTYPE.names
    nodes["left_child"] = np.where(leaf, -1, tree.left)
    nodes["right_child"] = np.where(leaf, -1, tree.right)
    nodes["feature"] = np.where(leaf, -2, cols[np.maximum(tree.feature, 0)])
    nodes["threshold"] = np.where(leaf, -2.0, threshold.astype(np.float64))
    nodes["n_node_samples"] = tree.counts.sum(axis=1).astype(np.int64)
    nodes["weighted_n_node_samples"] = tree.counts.sum(axis=1)
    if "missing_go_to_left" in names:
        nodes["missing_go_to_left"] = 1
    values = np.zeros((n, 1, 2), np.float64)
    values[:, 0, :] = tree.counts
    try:
        sk = Tree(n_features, np.array([2], dtype=np.intp), 1)
        sk.__setstate__({"max_depth": tree.depth(), "node_count": n, "nodes": nodes, "values": values})
    except Exception as exc:  # pragma: no cover - sklearn internals changed
        log.debug("compiled sklearn tree unavailable (%s); using the numpy walk", exc)
        return None
    return sk


class Segmenter:
    """Sky segmenter around a `J48Tree`. `m` shifts thresholds (m > 0: precision, m < 0: recall);
    m=None uses the model's shipped operating point (`operating_m` in the JSON, 0 if absent)."""

    def __init__(self, tree: J48Tree, m: float | None = None, name: str = ""):
        self.tree = tree
        self.m = float(getattr(tree, "operating_m_", 0.0) if m is None else m)
        self.name = name or getattr(tree, "name_", "")
        t = tree.tree_
        # Features actually tested, as paper numbers, and the column of each tree feature among them.
        used_cols = sorted(set(int(f) for f in t.feature if f >= 0))
        self.used_ids: list[int] = [int(tree.feature_ids_[c]) for c in used_cols]
        remap = np.full(len(tree.feature_ids_), -1, np.int64)
        remap[used_cols] = np.arange(len(used_cols))
        self._remap = remap
        thr = t.threshold if self.m == 0.0 else shifted_thresholds(t, tree.feature_sigma_, self.m)
        self.thresholds = np.asarray(thr, np.float32)
        # The same tree with feature indices into the used-feature stack (for apply_flat).
        self._local = FlatTree(
            np.where(t.feature >= 0, remap[np.maximum(t.feature, 0)], -1),
            self.thresholds,
            t.left,
            t.right,
            t.counts,
        )
        self._sk = _sklearn_tree(
            self._local, np.arange(max(len(used_cols), 1)), self.thresholds, max(len(used_cols), 1)
        )
        cls, self._unc = t.leaf_values()
        self._cls = cls.astype(bool)
        self._walk = _MaskWalk(self) if self.used_ids else None

    @classmethod
    def from_file(cls, path: str | Path, m: float | None = None) -> Segmenter:
        return cls(load_tree(path), m=m, name=Path(path).stem)

    def with_shift(self, m: float | None) -> Segmenter:
        """The same tree at shift m (absolute, not relative to this one's; None: operating point)."""
        return Segmenter(self.tree, m=m, name=self.name)

    # -- inference -----------------------------------------------------------------------------
    def leaves(self, feats: np.ndarray) -> np.ndarray:
        """Leaf index per row of `feats` (n, len(used_ids)) float32."""
        feats = np.ascontiguousarray(feats, dtype=np.float32)
        if self._sk is not None and feats.shape[1] > 0:
            return self._sk.apply(feats)
        return apply_flat(self._local, feats)

    def classify_features(self, feats: np.ndarray) -> np.ndarray:
        """Sky (bool) per row of `feats` (n, len(used_ids)), columns in `used_ids` order."""
        if not self.used_ids:
            return np.full(feats.shape[0], bool(self._cls[0]))
        return self._cls[self.leaves(feats)]

    def segment(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """rgb uint8 (H, W, 3) -> (sky mask bool (H, W), uncertainty float32 (H, W)).

        Uncertainty is the minority-class proportion of the training samples in the leaf reached.
        """
        if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise InputError(
                "image",
                None,
                f"expected a uint8 (H, W, 3) RGB array, got {getattr(rgb, 'dtype', type(rgb))} {getattr(rgb, 'shape', '')}",
            )
        if self._walk is not None and self._walk.ok:
            return self._walk.segment(rgb)
        return self.segment_reference(rgb)

    def segment_reference(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """segment() through the float feature stack and the compiled sklearn walk (the recipe the fast
        mask walk must equal bit for bit; the tests compare the two)."""
        h, w = rgb.shape[:2]
        if self.used_ids:
            feats = compute_features(rgb, self.used_ids).reshape(h * w, len(self.used_ids))
            leaf = self.leaves(feats)
        else:
            leaf = np.zeros(h * w, np.int64)
        return self._cls[leaf].reshape(h, w), self._unc[leaf].reshape(h, w)

    def __call__(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.segment(rgb)


class _MaskWalk:
    """The tree walked over whole-frame masks (numpy/OpenCV), the numpy backend's fast path.

    From the root down, each node splits its pixel mask by its test (features/thresholds.py threshold_test: integer keys
    against bounds found once, tests on one value per frame decided once for the frame) and subtrees no
    pixel reaches are skipped, so their features are never computed. The leaf each pixel reaches is
    written into a uint8 leaf-index plane (the heaviest training leaf as the fill), then two look-ups give
    the mask and the uncertainty: the same leaves, hence the same output, as the per-pixel walk.
    """

    def __init__(self, seg: Segmenter):
        t = seg.tree.tree_
        self.left, self.right = t.left.tolist(), t.right.tolist()
        leaves = [k for k in range(t.n_nodes) if t.feature[k] < 0]
        self.ok = len(leaves) <= 256  # cv2.LUT needs uint8 indices
        self.leaf_pos = {k: j for j, k in enumerate(leaves)}
        self.fill = self.leaf_pos[max(leaves, key=lambda k: float(t.counts[k].sum()))] if leaves else 0
        self.sky_lut = np.zeros(256, np.uint8)
        self.unc_lut = np.zeros(256, np.float32)
        for k, j in self.leaf_pos.items():
            self.sky_lut[j] = seg._cls[k]
            self.unc_lut[j] = seg._unc[k]
        used = {int(seg.tree.feature_ids_[f]) for f in t.feature if f >= 0}
        otsu_maps = (
            OTSU_REL,
            OTSU_MEANS,
            OTSU_ABOVE,
            OTSU_ETA,
            OTSU_HORIZON,
            OTSU_STRAIGHT,
        )
        chans = {m[i] if isinstance(m[i], str) else m[i][0] for m in otsu_maps for i in used if i in m}
        self.otsu_group = tuple(
            sorted(chans)
        )  # their Otsu statistics in one go (features/flight.py otsu_many)
        tests: dict = {}
        self.test: list = [None] * t.n_nodes
        for k in range(t.n_nodes):
            if t.feature[k] >= 0:
                key = (int(seg.tree.feature_ids_[t.feature[k]]), float(seg.thresholds[k]))
                if key not in tests:
                    tests[key] = threshold_test(key[0], seg.thresholds[k])
                self.test[k] = tests[key]

    def segment(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        frame = Frame(check_rgb(rgb))
        if self.otsu_group:
            frame.flight.otsu_group = self.otsu_group
        h, w = frame.h, frame.w
        # ids holds a leaf index per pixel. Each stacked region (node, mask or None for every pixel, pixel
        # count, v) is known to hold the index v; masks are disjoint 0/255 planes. A leaf child of a split
        # is written over the whole region at once (its pixels need no mask of their own), the other child
        # going on with that index.
        ids = np.full((h, w), self.fill, np.uint8)
        stack = [(0, None, h * w, self.fill)]
        while stack:
            k, mask, count, v = stack.pop()
            test = self.test[k]
            if test is None:
                j = self.leaf_pos[k]
                if j != v:
                    if mask is None:
                        ids.fill(j)
                    else:
                        cv2.bitwise_xor(ids, j ^ v, dst=ids, mask=mask)  # v ^ (j ^ v) = j
                continue
            rows = None
            if mask is not None and getattr(test, "rows_hint", False):
                _, y0, _, bh = cv2.boundingRect(mask)
                rows = (y0, y0 + bh)
            r = test(frame, rows)
            if isinstance(r, bool):  # one value for the frame: one branch, the same pixels
                stack.append((self.left[k] if r else self.right[k], mask, count, v))
                continue
            left, right = self.left[k], self.right[k]
            lm = r if mask is None else cv2.bitwise_and(mask, r)  # masks and tests are 0/255
            n_left = cv2.countNonZero(lm)
            if n_left == 0:
                stack.append((right, mask, count, v))
            elif n_left == count:
                stack.append((left, lm, count, v))
            elif self.test[right] is None or self.test[left] is None:
                leaf, other = (right, left) if self.test[right] is None else (left, right)
                j = self.leaf_pos[leaf]
                if j != v:
                    if mask is None:
                        ids.fill(j)
                    else:
                        cv2.bitwise_xor(ids, j ^ v, dst=ids, mask=mask)
                if other == left:
                    stack.append((left, lm, n_left, j))
                else:
                    rm = cv2.bitwise_not(r) if mask is None else cv2.bitwise_xor(mask, lm)
                    stack.append((right, rm, count - n_left, j))
            else:
                rm = cv2.bitwise_not(r) if mask is None else cv2.bitwise_xor(mask, lm)
                stack.append((right, rm, count - n_left, v))
                stack.append((left, lm, n_left, v))
        return cv2.LUT(ids, self.sky_lut).view(bool), cv2.LUT(ids, self.unc_lut)


def load_segmenter(name: str = DEFAULT_MODEL, m: float | None = None) -> Segmenter:
    """A shipped tree by name (MODEL_NAMES: the paper's four, flight_tree, flight_bf_tree; default bf_tree), at its
    shipped operating point unless m is given (m = 0: the tree as learned)."""
    name = ALIASES.get(name, name)
    return Segmenter(load_tree(model_path(name)), m=m, name=name)
