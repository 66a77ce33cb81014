"""Look check: how well do the shipped sky trees (trained on real photographs) segment rendered frames?

    python -m ssa_sim.tools.segcheck [--world W] [--trees bf_tree,full_tree] [--every 12]

Renders every `--every`-th frame of the 8 s fly-through (`ssa_sim.cli.render.flight_path`) under
each sky preset and prints, per preset and tree, the sky precision and recall against the renderer's
ground-truth mask. A development aid for tuning the look (docs/rendering.md quotes its output).
"""

from __future__ import annotations

import argparse

import numpy as np

from ssa_sim.render.flight_path import DEFAULT_WORLD, flight_path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ssa_sim.tools.segcheck", description=__doc__.splitlines()[0])
    ap.add_argument("--world", default=str(DEFAULT_WORLD))
    ap.add_argument("--trees", default="bf_tree,full_tree")
    ap.add_argument("--every", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)

    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import PRESETS
    from ssa_sim.vision.segmenter import load_segmenter
    from ssa_sim.world import load_world

    world = load_world(args.world)
    trees = {n: load_segmenter(n) for n in args.trees.split(",")}
    poses = flight_path(8.0)[:: max(args.every, 1)]
    for sky in PRESETS:
        r = get_renderer(world, sky=sky, seed=args.seed)
        counts = {n: np.zeros(3) for n in trees}  # true positives, false positives, false negatives
        for p, roll, pitch, yaw in poses:
            f = r.render(p, roll, pitch, yaw)
            for n, seg in trees.items():
                m, _ = seg.segment(f.rgb)
                counts[n] += (np.sum(m & f.sky_mask), np.sum(m & ~f.sky_mask), np.sum(~m & f.sky_mask))
        for n, (tp, fp, fn) in counts.items():
            print(
                f"{sky:10s} {n:14s} precision {tp / max(tp + fp, 1):.3f} recall {tp / max(tp + fn, 1):.3f}"
                f"  ({len(poses)} frames)"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
