"""WEKA ARFF files of pixel samples, for cross-checks of the trees with WEKA's own J48."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ssa_sim.atomic import write_text
from ssa_sim.vision.trees.j48 import CLASSES


def write_arff(
    path: str | Path, X: np.ndarray, y: np.ndarray, names: list[str], relation: str = "sky"
) -> None:
    """WEKA ARFF file of samples X (n, k) and labels y (0 not sky, 1 sky), for cross-checks with J48.

    Values are written with 9 significant digits, enough to round-trip float32 exactly.
    """
    lines = [f"@relation {relation}", ""]
    lines += [f"@attribute {n} numeric" for n in names]
    lines += ["@attribute class {not_sky,sky}", "", "@data"]
    cls = np.asarray(CLASSES)[np.asarray(y, np.int64)]
    X = np.asarray(X, np.float32)
    for row, c in zip(X, cls, strict=True):
        lines.append(",".join(f"{float(v):.9g}" for v in row) + f",{c}")
    write_text(path, "\n".join(lines) + "\n")
