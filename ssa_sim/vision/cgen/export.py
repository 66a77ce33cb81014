"""Export a trained tree AND the features it needs as one portable C99 file: `generate_c(tree)`.

The generated file defines

    size_t ssa_workspace_bytes(int w, int h);
    int ssa_segment_ws(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out,
                       void *ws, size_t ws_bytes);
    int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out);

`rgb` is row-major interleaved RGB (h * w * 3 bytes); `sky_out` receives 1 (sky) / 0, `uncert_out`
(may be NULL) the leaf's minority-class proportion. `ssa_segment_ws` works in caller-owned memory `ws`
(at least ssa_workspace_bytes(w, h) bytes, one per thread) and allocates nothing: the call for a stream of
frames. `ssa_segment` mallocs and frees that workspace itself. Both return 0, or -2 for an image below
3x3; -3: workspace too small, -1: malloc failed.

Bit-exact agreement with the Python segmenter: the feature code (plan.py, planes.py, flight.py,
render.py) mirrors the float32 operation order of the numpy features (features/spec.py), thresholds and
uncertainties are written as C99 hex float literals (exact), and the file must be compiled WITHOUT
floating-point contraction or fast-math
(`-ffp-contract=off`; compile.compile_shared does that, with -O3 so that the window loops vectorise), so
every float32 operation rounds like numpy's. csegmenter.CSegmenter compiles and calls it.
"""

from __future__ import annotations

import numpy as np

from ssa_sim.vision.cgen import flight as cflight
from ssa_sim.vision.cgen.plan import LAZY, condition, plan, prepare
from ssa_sim.vision.cgen.render import Peel, Walk, render
from ssa_sim.vision.cgen.source import c_float
from ssa_sim.vision.trees.flat import shifted_thresholds
from ssa_sim.vision.trees.j48 import J48Tree


def tree_c_body(
    tree: J48Tree,
    cond,
    thresholds: np.ndarray | None = None,
    indent: str = "            ",
    pre=None,
    start: int = 0,
) -> str:
    """Nested if/else evaluating the (sub)tree below node `start` for one pixel; `cond(paper_id,
    threshold)` is the C test and `pre(paper_id)` (optional) a C statement to run before it, or None."""
    t = tree.tree_
    thr = t.threshold if thresholds is None else np.asarray(thresholds, np.float32)
    cls, unc = t.leaf_values()
    out: list[str] = []

    def visit(k: int, ind: str) -> None:
        if t.feature[k] < 0:
            out.append(
                f"{ind}sky = {int(cls[k])}; unc = {c_float(unc[k])}; /* leaf {k}: {t.counts[k][0]:.0f}/{t.counts[k][1]:.0f} */"
            )
            return
        fid = tree.feature_ids_[t.feature[k]]
        stmt = pre(fid) if pre is not None else None
        if stmt:
            out.append(f"{ind}{stmt}")
        out.append(f"{ind}if ({cond(fid, float(thr[k]))}) {{ /* f{fid} <= {float(thr[k]):.7g} */")
        visit(int(t.left[k]), ind + "    ")
        out.append(f"{ind}}} else {{")
        visit(int(t.right[k]), ind + "    ")
        out.append(f"{ind}}}")

    visit(start, indent)
    return "\n".join(out)


def generate_c(tree: J48Tree, name: str = "tree", m: float = 0.0, debug_planes: bool = False) -> str:
    """The complete C99 source for `tree` (thresholds shifted by m * sigma when m != 0)."""
    t = tree.tree_
    used = sorted(set(int(tree.feature_ids_[f]) for f in t.feature if f >= 0))
    # Tests on one value per frame at the top are decided once per frame: each subtree below them gets
    # its own row loops and peeled path.
    starts, stack = [], [0]
    while stack:
        k = stack.pop()
        if t.feature[k] >= 0 and int(tree.feature_ids_[t.feature[k]]) in cflight.CONSTANT:
            stack += [int(t.right[k]), int(t.left[k])]
        else:
            starts.append(k)
    paths = {k: _peel_path(tree, k) for k in starts}
    peeled = tuple(sorted({int(tree.feature_ids_[t.feature[k]]) for p in paths.values() for k, _ in p[:-1]}))
    fplan = plan(used, debug_planes=debug_planes, planes_for=peeled)
    thr = t.threshold if m == 0.0 else np.asarray(shifted_thresholds(t, tree.feature_sigma_, m), np.float32)
    cls, unc = t.leaf_values()

    def cond(fid, th):
        return condition(fplan, fid, th)

    def pre(fid):
        return prepare(fplan, fid)

    def build(k: int) -> Walk:
        if k not in paths:  # a per-frame test
            c = cond(int(tree.feature_ids_[t.feature[k]]), float(thr[k]))
            return Walk(split=(c, build(int(t.left[k])), build(int(t.right[k]))))
        walk = Walk(body=tree_c_body(tree, cond, thr, pre=pre, start=k))
        path = paths[k]
        if not path:
            return walk
        # Peel the heaviest leaf (training counts) reached through tests on non-lazy features only: each
        # row gets that leaf's output and, as one vectorised pass, the test at which each pixel leaves the
        # path; the pixels that leave it walk the subtree beside that test, one pass per test (no
        # mispredicted branch per pixel on the tests most pixels end at, none re-tested).
        leaf = path[-1][0]
        terms, stays = [], []
        for j, (n, went_left) in enumerate(path[:-1], start=1):  # code = j where test j is the first left
            c = cond(int(tree.feature_ids_[t.feature[n]]), float(thr[n]))
            terms.append(f"{j} * ({' & '.join([*stays, f'!({c})' if went_left else f'({c})'])})")
            stays.append(f"({c})" if went_left else f"!({c})")
        code, exits, exit_lazy = " + ".join(terms), [], []  # arithmetic, not ?:, so that the loop vectorises
        for n, went_left in path[:-1]:
            other = int(t.right[n] if went_left else t.left[n])
            exits.append(tree_c_body(tree, cond, thr, pre=pre, start=other))
            first = int(tree.feature_ids_[t.feature[other]]) if t.feature[other] >= 0 else None
            exit_lazy.append(pre(first) if first in LAZY else None)
        walk.peel = Peel(
            sky=int(cls[leaf]),
            unc=c_float(unc[leaf]),
            code=code,
            exits=exits,
            exit_lazy=exit_lazy,
            comment=f"peeled leaf {leaf} ({len(exits)} tests): "
            + ", ".join(
                f"f{int(tree.feature_ids_[t.feature[n]])} {'<=' if lt else '>'} {float(thr[n]):.7g}"
                for n, lt in path[:-1]
            ),
        )
        return walk

    walk = build(0)
    return render(
        fplan,
        walk,
        comment=f"ssa_sim sky segmenter '{name}' (m = {m}), features {used}",
        debug_planes=debug_planes,
    )


def _peel_path(tree: J48Tree, start: int = 0) -> list[tuple[int, bool]]:
    """[(node, went left), ..., (leaf, _)] from node `start` to the leaf below it with the most training
    samples among those whose path tests only non-lazy features; [] if `start` is a leaf or there is none."""
    t = tree.tree_
    best: list = [0.0, []]

    def visit(k: int, path: list) -> None:
        if t.feature[k] < 0:
            if path and float(t.counts[k].sum()) > best[0]:
                best[0], best[1] = float(t.counts[k].sum()), [*path, (k, True)]
            return
        if int(tree.feature_ids_[t.feature[k]]) in LAZY:
            return
        visit(int(t.left[k]), [*path, (k, True)])
        visit(int(t.right[k]), [*path, (k, False)])

    visit(start, [])
    return best[1]
