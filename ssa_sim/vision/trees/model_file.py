"""Model files: a J48Tree from its versioned JSON (`load_tree`, `tree_from_dict`), every field validated.

A missing or malformed file raises `ssa_sim.errors.ModelFileError` naming the file and the field.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ssa_sim.errors import ModelFileError
from ssa_sim.vision.features.spec import FEATURE_NAMES
from ssa_sim.vision.trees.flat import FlatTree
from ssa_sim.vision.trees.j48 import FORMAT, VERSION, J48Tree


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
