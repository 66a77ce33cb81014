"""Rendered campus frames with the renderer's ground truth, as a mask folder for `eval-seg`.

    .venv/bin/python experiments/segmentation/rendered_campus.py [--frames 40] [--out results/segmentation/rendered_campus]
    python -m ssa_sim eval-seg --data results/segmentation/rendered_campus --size 0 --out results/segmentation/eval_rendered

Frames are taken every `--step` seconds along the render package's flight path over worlds/tudelft_campus
(coordinated-turn roll, climb pitch), under every sky preset; images/NAME.png + masks/NAME.png with
255 = sky (the ray hit nothing), 0 = not sky. The real-trained trees are scored on them (issue: "the
real-trained BF-tree scored on rendered campus frames against the renderer's ground truth").
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def main() -> int:
    import cv2
    import numpy as np
    from tqdm import tqdm

    from ssa_sim.atomic import atomic_dir
    from ssa_sim.cli.render import flight_path
    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import PRESETS
    from ssa_sim.world import load_world

    ap = argparse.ArgumentParser()
    ap.add_argument("--world", default=str(ROOT / "worlds" / "tudelft_campus.yaml"))
    ap.add_argument("--frames", type=int, default=40, help="frames per sky preset")
    ap.add_argument("--step", type=float, default=1.0, help="seconds between frames along the path")
    ap.add_argument("--out", default=str(ROOT / "results" / "segmentation" / "rendered_campus"))
    args = ap.parse_args()
    world = load_world(args.world)
    poses = flight_path(args.frames * args.step, rate_hz=1.0 / args.step)[: args.frames]
    with atomic_dir(args.out) as tmp:
        (tmp / "images").mkdir()
        (tmp / "masks").mkdir()
        for sky in PRESETS:
            r = get_renderer(world, sky=sky, seed=1)
            for k, (pos, roll, pitch, yaw) in enumerate(tqdm(poses, desc=sky, unit="frame")):
                f = r.render(pos, roll, pitch, yaw)
                name = f"{sky}_{k:03d}"
                cv2.imwrite(str(tmp / "images" / f"{name}.png"), cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR))
                cv2.imwrite(str(tmp / "masks" / f"{name}.png"), np.where(f.sky_mask, 255, 0).astype(np.uint8))
    print(f"wrote {len(PRESETS) * len(poses)} frames to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
