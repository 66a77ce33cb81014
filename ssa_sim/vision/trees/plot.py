"""Drawing a tree like the paper's Figure 2 (left branch: test true, <=; right: false, >)."""

from __future__ import annotations

from pathlib import Path

from ssa_sim.vision.trees.j48 import CLASSES, J48Tree


def draw_tree(tree: J48Tree, path: str | Path, title: str = "", names: dict[int, str] | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ssa_sim.atomic import atomic_file

    if names is None:
        from ssa_sim.vision.features.spec import FEATURE_NAMES as names  # noqa: N811
    t = tree.tree_
    pos: dict[int, tuple[float, float]] = {}
    counter = [0]

    def layout(k: int, depth: int) -> float:
        if t.feature[k] < 0:
            x = float(counter[0])
            counter[0] += 1
        else:
            x = 0.5 * (layout(int(t.left[k]), depth + 1) + layout(int(t.right[k]), depth + 1))
        pos[k] = (x, -depth)
        return x

    layout(0, 0)
    n_leaves = counter[0]
    depth = -min(y for _, y in pos.values())
    fig, ax = plt.subplots(figsize=(max(6, 1.5 * n_leaves), 1.3 * (depth + 1) + 0.6), dpi=110)
    for k, (x, y) in pos.items():
        if t.feature[k] >= 0:
            for child, lab in ((int(t.left[k]), "<="), (int(t.right[k]), ">")):
                cx, cy = pos[child]
                ax.plot([x, cx], [y, cy], color="0.5", lw=1, zorder=1)
                ax.text(
                    (x + cx) / 2,
                    (y + cy) / 2,
                    lab,
                    fontsize=7,
                    ha="center",
                    va="center",
                    color="0.3",
                    bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none"),
                )
            fid = tree.feature_ids_[t.feature[k]]
            txt = f"{names.get(fid, fid)} (f{fid})\n<= {float(t.threshold[k]):.4g}"
            ax.text(
                x,
                y,
                txt,
                ha="center",
                va="center",
                fontsize=8,
                zorder=2,
                bbox=dict(boxstyle="round", fc="#eef", ec="#446"),
            )
        else:
            c = t.counts[k]
            cls = CLASSES[tree.leaf_class_[k]]
            fc = "#9cf" if cls == "sky" else "#bbb"
            txt = f"{cls}\n{c[0]:.0f} / {c[1]:.0f}\nunc {tree.leaf_uncertainty_[k]:.2f}"
            ax.text(
                x,
                y,
                txt,
                ha="center",
                va="center",
                fontsize=7,
                zorder=2,
                bbox=dict(boxstyle="square", fc=fc, ec="k"),
            )
    ax.set_xlim(-0.7, n_leaves - 0.3)
    ax.set_ylim(-depth - 0.6, 0.6)
    ax.axis("off")
    if title:
        ax.set_title(title + "  (leaf: not sky / sky training counts)", fontsize=9)
    fig.tight_layout()
    path = Path(path)
    with atomic_file(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
