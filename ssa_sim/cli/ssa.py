"""`python -m ssa_sim bench ssa`: per-frame cost of the SSA perception (binning + detector + policy)."""

from __future__ import annotations

import argparse


def register_bench(bench_subparsers: argparse._SubParsersAction) -> None:
    p = bench_subparsers.add_parser("ssa", help="per-frame cost of horizon binning, filtering and policy")
    p.add_argument("--mode", choices=["earth", "body"], default="earth")
    p.add_argument("--frames", type=int, default=2000, help="frames per repeat")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--width", type=int, default=160)
    p.add_argument("--height", type=int, default=120)
    p.set_defaults(func=bench_ssa)


def bench_ssa(args: argparse.Namespace) -> int:
    import math
    import time

    import numpy as np

    from ssa_sim.perception.bins import HorizonBinner
    from ssa_sim.perception.detector import Detector
    from ssa_sim.policies.ascend import RotorcraftPolicy
    from ssa_sim.policies.config import SsaConfig
    from ssa_sim.render.camera import CameraModel
    from ssa_sim.rng import child_rng

    if args.frames < 1 or args.repeats < 1:
        from ssa_sim.errors import InputError

        raise InputError("--frames/--repeats", None, "must be at least 1")
    cam = CameraModel(width=args.width, height=args.height)
    cfg = SsaConfig(bin_mode=args.mode)
    binner = HorizonBinner.from_config(cam, cfg)
    det, pol = Detector(cfg), RotorcraftPolicy(cfg)
    rng = child_rng(0, "bench.ssa")
    # A skyline: buildings of random heights over the lower part of the image, a few noise pixels.
    h, w = cam.height, cam.width
    masks = []
    for _ in range(16):
        sky = np.ones((h, w), bool)
        x = 0
        while x < w:
            bw = int(rng.integers(5, 30))
            sky[int(rng.integers(h // 4, h)) :, x : x + bw] = False
            x += bw
        sky[rng.random((h, w)) < 0.01] = False
        masks.append(sky)
    unc = rng.uniform(0.0, 0.3, (h, w)).astype(np.float32)
    att = rng.normal(0.0, math.radians(8.0), (args.frames, 2))
    cpu_ms, wall_ms = [], []
    for _ in range(args.repeats):
        det.reset()
        c0, t0 = time.process_time(), time.perf_counter()
        for i in range(args.frames):
            d = det.update(binner.measure(masks[i % 16], unc, att[i, 0], att[i, 1]), 1.0 / 30.0)
            pol.decide(d, att[i, 0], att[i, 1])
        # CPU time is the cost of the code; wall time also holds what other processes took from us
        cpu_ms.append((time.process_time() - c0) / args.frames * 1e3)
        wall_ms.append((time.perf_counter() - t0) / args.frames * 1e3)
    print(f"mode {args.mode}, {w}x{h}, {cfg.n_bins} bins, {args.frames} frames x {args.repeats} repeats")
    print("per-frame CPU ms (each repeat):  " + " ".join(f"{v:.4f}" for v in cpu_ms))
    print("per-frame wall ms (each repeat): " + " ".join(f"{v:.4f}" for v in wall_ms))
    print(f"median wall ms {float(np.median(wall_ms)):.4f}")
    print(f"ssa_frame_ms {float(np.median(cpu_ms)):.4f}")
    return 0
