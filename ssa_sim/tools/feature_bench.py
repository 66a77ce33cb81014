"""Per-frame timings of the numpy sky features (a benchmark, not a test): `python -m ssa_sim.tools.feature_bench`."""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence

import cv2
import numpy as np

from ssa_sim.vision.features.compute import compute_features, feature_planes
from ssa_sim.vision.features.spec import ALL_FEATURES, BF_FEATURES, FEATURE_NAMES, feature_index


def main(argv: Sequence[str] | None = None) -> int:
    """`python -m ssa_sim.tools.feature_bench [--size WxH] [--repeats N]`: per-frame feature timings.

    Prints, per frame, the median and minimum wall time over repeats and the median CPU time of the
    process (all threads), for: the paper's BF-tree features, the BF candidate set, all 34, and each
    feature alone; ends with one line `bf_features_us <median wall time>`. Pin it to one core
    (`taskset -c 0`); on a loaded machine the CPU time is the steadier figure.
    """
    ap = argparse.ArgumentParser(prog="python -m ssa_sim.tools.feature_bench")
    ap.add_argument("--size", default="160x120")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--frames", type=int, default=100)
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    rng = np.random.default_rng(0)
    img = cv2.GaussianBlur(rng.integers(0, 256, (h, w, 3), dtype=np.uint8), (7, 7), 2.0)

    def per_frame_us(fn, frames: int) -> tuple[float, float, float]:
        for _ in range(frames):  # warm-up: allocator and caches settle over the first calls
            fn()
        wall, cpu = [], []
        for _ in range(args.repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(frames):
                fn()
            wall.append((time.perf_counter() - t0) / frames * 1e6)
            cpu.append((time.process_time() - c0) / frames * 1e6)
        return float(np.median(wall)), float(np.min(wall)), float(np.median(cpu))

    paper_bf = [feature_index(n) for n in ("fd_ycbcr", "fd_cbcr", "patch_texture", "cr", "i1")]
    buf = np.empty((h, w, len(paper_bf)), np.float32)
    rows = [
        ("paper BF-tree set (planes)", lambda: feature_planes(img, paper_bf), args.frames),
        (
            "paper BF-tree set (compute_features, out=)",
            lambda: compute_features(img, paper_bf, out=buf),
            args.frames,
        ),
        (
            "paper BF-tree set (compute_features, new array)",
            lambda: compute_features(img, paper_bf),
            args.frames,
        ),
        (
            "BF candidates 7-16,18-21,25-29,33-34 (planes)",
            lambda: feature_planes(img, BF_FEATURES),
            args.frames // 5,
        ),
        ("all 34 (planes)", lambda: feature_planes(img, ALL_FEATURES), args.frames // 5),
    ]
    print(f"feature timings per {w}x{h} frame over {args.repeats} repeats, microseconds:")
    print(f"  {'':50s} {'wall med':>9s} {'wall min':>9s} {'cpu med':>9s}")
    for _label, fn, frames in rows:  # settle the allocator on the largest working set first
        for _ in range(max(frames, 1)):
            fn()
    results = {}
    for label, fn, frames in rows:
        results[label] = r = per_frame_us(fn, max(frames, 1))
        print(f"  {label:50s} {r[0]:9.1f} {r[1]:9.1f} {r[2]:9.1f}")
    for fid in ALL_FEATURES:
        r = per_frame_us(lambda fid=fid: feature_planes(img, [fid]), max(args.frames // 5, 1))
        print(f"  {fid:2d} {FEATURE_NAMES[fid]:47s} {r[0]:9.1f} {r[1]:9.1f} {r[2]:9.1f}")
    print(f"bf_features_us {results['paper BF-tree set (planes)'][0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
