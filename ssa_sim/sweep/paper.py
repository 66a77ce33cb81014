"""The paper's section 4 figures (de Croon et al., Sky Segmentation Approach), for the results table.

Keyed by the cell's levels on the axes `vehicle` (helicopter, fixed_wing), `condition` (with_state,
no_state) and `path` (simple, complex, control_250m), as experiments/sweeps/paper_table.yaml names
them. Only what the text states is here: the paper gives crash counts for the simple and complex
paths and the mean height and its standard deviation (over the run) for the 250 m control paths.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PaperFigure:
    crashes: float | None = None
    height_mean_m: float | None = None
    height_std_m: float | None = None
    where: str = ""


PAPER: dict[tuple[str, str, str], PaperFigure] = {
    # 4.2.2: "No crashes occurred"; control: h = 249.3 m, sigma(h) = 0.38.
    ("helicopter", "with_state", "simple"): PaperFigure(crashes=0, where="4.2.2, Fig. 10"),
    ("helicopter", "with_state", "complex"): PaperFigure(crashes=0, where="4.2.2, Fig. 10"),
    ("helicopter", "with_state", "control_250m"): PaperFigure(
        height_mean_m=249.3, height_std_m=0.38, where="4.2.2"
    ),
    # 4.2.2: "does not crash into any obstacles in either waypoint configuration"; control 305.6 m, 29.7.
    ("helicopter", "no_state", "simple"): PaperFigure(crashes=0, where="4.2.2, Fig. 11"),
    ("helicopter", "no_state", "complex"): PaperFigure(crashes=0, where="4.2.2, Fig. 11"),
    ("helicopter", "no_state", "control_250m"): PaperFigure(
        height_mean_m=305.6, height_std_m=29.7, where="4.2.2"
    ),
    # 4.3.2: two crashes on the simple path, one on the complex path; control 252.3 m, 0.70.
    ("fixed_wing", "no_state", "simple"): PaperFigure(crashes=2, where="4.3.2, Fig. 12"),
    ("fixed_wing", "no_state", "complex"): PaperFigure(crashes=1, where="4.3.2, Fig. 12"),
    ("fixed_wing", "no_state", "control_250m"): PaperFigure(
        height_mean_m=252.3, height_std_m=0.70, where="4.3.2"
    ),
}


def paper_figure(levels: dict[str, str]) -> PaperFigure | None:
    """The paper's figure for a cell, when its vehicle/condition/path levels name one (else None).

    A cell that also varies other parameters (e.g. ssa.tau_b) is not the paper's setting: None.
    """
    keys = ("vehicle", "condition", "path")
    if any(k not in levels for k in keys) or set(levels) - set(keys):
        return None
    return PAPER.get(tuple(levels[k] for k in keys))
