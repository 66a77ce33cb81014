"""Commands of the vision package: `eval-seg`, `train-tree`, `export-c`, and `bench segment` (paper and flight trees)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("eval-seg", help="score sky segmenters (trees and baselines) on a mask folder")
    p.add_argument(
        "--data", required=True, help="mask folder: DIR/images/NAME.jpg|png and DIR/masks/NAME.png"
    )
    p.add_argument(
        "--methods",
        nargs="+",
        default=None,
        help="methods to score (default: all ten: six trees, four baselines)",
    )
    p.add_argument("--trees", default=None, help="folder with <tree>.json models (default: the shipped ones)")
    p.add_argument("--out", required=True, help="output folder (metrics.json, curves, PNG plots)")
    p.add_argument("--size", type=int, default=120, help="LMimresizecrop size (0: score images as stored)")
    p.add_argument(
        "--no-curves", action="store_true", help="operating points only (faster): no curves.json, no PR plots"
    )
    p.set_defaults(func=_eval_seg)

    p = sub.add_parser("train-tree", help="train the J48-style sky trees from labelled photographs")
    p.add_argument("--config", default="experiments/segmentation/train_trees.yaml")
    p.add_argument("--out", default=None, help="output folder (default: the package models folder)")
    p.add_argument("--data-root", default=None, help="override the config's data_root")
    p.set_defaults(func=_train_tree)

    p = sub.add_parser("export-c", help="write the portable C99 segmenter (tree + its features)")
    p.add_argument("--tree", default="bf_tree", help="shipped tree name or a model JSON path")
    p.add_argument(
        "--m",
        type=float,
        default=None,
        help="threshold shift in sigmas (m > 0: precision; default: the model's operating point)",
    )
    p.add_argument("--out", required=True, help="output .c file")
    p.set_defaults(func=_export_c)


def register_bench(bench: argparse._SubParsersAction) -> None:
    p = bench.add_parser("segment", help="sky segmentation frames/s at 160x120 (features included)")
    p.add_argument(
        "--tree",
        default="bf",
        help="tree: bf, full, hsv, noy, flight, flight_bf, a shipped name or a JSON path",
    )
    p.add_argument("--backend", choices=("numpy", "c"), default="numpy")
    p.add_argument("--frames", type=int, default=200, help="frames per repeat")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument(
        "--data", default=None, help="mask folder whose photos (resized to 160x120) are the frames"
    )
    p.add_argument("--portable", action="store_true", help="C backend: no -march=native")
    p.set_defaults(func=_bench_segment)


def _segmenter(name: str, m: float | None = None):
    from ssa_sim.vision.segmenter import ALIASES, MODEL_NAMES, Segmenter, load_segmenter

    if ALIASES.get(name, name) in MODEL_NAMES:
        return load_segmenter(name, m=m)
    return Segmenter.from_file(name, m=m)


def _eval_seg(args: argparse.Namespace) -> int:
    from ssa_sim.errors import InputError
    from ssa_sim.vision.datasets import list_mask_folder, read_pair
    from ssa_sim.vision.evaluate import DEFAULT_METHODS, TREE_METHODS, evaluate, format_table, write_report
    from ssa_sim.vision.segmenter import Segmenter

    methods = args.methods or list(DEFAULT_METHODS)
    segs = {}
    if args.trees:
        for t in (m for m in methods if m in TREE_METHODS):
            segs[t] = Segmenter.from_file(Path(args.trees) / f"{t}.json")
    items = list_mask_folder(args.data)
    size = args.size or None
    if size is not None and size < 3:
        raise InputError("--size", None, "must be 0 or >= 3")

    def samples():
        for name, ip, mp in items:
            s = read_pair(name, ip, mp, size)
            yield s.name, s.rgb, s.mask

    res = evaluate(samples(), methods=methods, segmenters=segs, curves=not args.no_curves, total=len(items))
    metrics = write_report(res, args.out, title=Path(args.data).name)
    print(format_table(metrics))
    print(f"{len(res.names)} images ({int(res.subset(0.25).sum())} with > 25 % sky); results in {args.out}")
    return 0


def _train_tree(args: argparse.Namespace) -> int:
    from ssa_sim.vision.training.config import load_config
    from ssa_sim.vision.training.train import train_trees

    cfg = load_config(args.config)
    # default: the shipped models, ssa_sim/vision/models (this file is ssa_sim/cli/vision.py)
    out = Path(args.out) if args.out else Path(__file__).resolve().parents[1] / "vision" / "models"
    summary = train_trees(cfg, args.config, out, data_root=args.data_root)
    for name, t in summary["trees"].items():
        acc = t["holdout_accuracy"]
        print(
            f"{name}: {t['leaves']} leaves (grown {t['leaves_grown']}), depth {t['depth']}, "
            f"features {t['used_features']} ({', '.join(t['used_names'])}), holdout accuracy {acc if acc is None else round(acc, 4)}"
        )
    print(f"models written to {out} in {summary['seconds']} s")
    return 0


def _export_c(args: argparse.Namespace) -> int:
    from ssa_sim.atomic import write_text
    from ssa_sim.vision.cgen.export import generate_c

    seg = _segmenter(args.tree, args.m)
    write_text(args.out, generate_c(seg.tree, seg.name, m=seg.m))
    print(
        f"wrote {args.out} (features {seg.used_ids}); compile with: cc -std=c99 -O3 -ffp-contract=off -c {args.out}"
    )
    return 0


def _bench_frames(data: str | None, n: int):
    """n distinct 160x120 RGB frames: real photos if available, else synthetic sky/ground frames."""
    import cv2
    import numpy as np

    frames = []
    folder = (
        Path(data)
        if data
        else Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "sky" / "camvid" / "test"
    )
    if (folder / "images").is_dir():
        for p in sorted((folder / "images").iterdir())[:n]:
            img = cv2.imread(str(p))
            if img is not None:
                frames.append(
                    np.ascontiguousarray(
                        cv2.cvtColor(
                            cv2.resize(img, (160, 120), interpolation=cv2.INTER_AREA), cv2.COLOR_BGR2RGB
                        )
                    )
                )
    if not frames:
        from ssa_sim.rng import child_rng

        rng = child_rng(0, "bench.segment")
        for _ in range(min(n, 32)):
            f = np.zeros((120, 160, 3), np.uint8)
            hor = int(rng.integers(30, 90))
            f[:hor] = (rng.integers(120, 200), rng.integers(160, 220), 250)
            f[hor:] = rng.integers(20, 120, (120 - hor, 160, 3))
            frames.append(f)
    return frames


def _bench_segment(args: argparse.Namespace) -> int:
    """Frames/s of whole-frame segmentation, features included, on distinct 160x120 frames.

    numpy: `Segmenter.segment(frame)` (new output arrays each call). c: `CSegmenter.segment_into(frame,
    sky, unc)` through ctypes into reused outputs, i.e. the per-frame call of a camera loop; the C side
    allocates nothing (a per-thread workspace); the time includes the Python loop, argument checks and
    the ctypes call (3-4 us of the frame).
    """
    import statistics
    import time

    frames = _bench_frames(args.data, args.frames)
    seg = _segmenter(args.tree)
    build = ""
    if args.backend == "c":
        import numpy as np

        from ssa_sim.vision.cgen.compile import CFLAGS
        from ssa_sim.vision.cgen.csegmenter import CSegmenter

        native = not args.portable
        cseg = CSegmenter.build(seg.tree, seg.name, m=seg.m, native=native)
        build = (
            f", C build {'native (-march=native)' if native else 'portable (no -march)'}: {' '.join(CFLAGS)}"
        )
        sky = np.empty((120, 160), np.uint8)
        unc = np.empty((120, 160), np.float32)

        def run(f):
            cseg.segment_into(f, sky, unc)
    else:
        run = seg.segment
    for f in frames[:10]:
        run(f)  # warm-up
    rates, cpu_rates = [], []
    for _ in range(args.repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        for k in range(args.frames):
            run(frames[k % len(frames)])
        rates.append(args.frames / (time.perf_counter() - t0))
        cpu_rates.append(args.frames / max(time.thread_time() - c0, 1e-9))
    print(
        f"tree {seg.name} (m = {seg.m}), backend {args.backend}, features {seg.used_ids}, "
        f"{len(frames)} distinct 160x120 frames{build}",
        file=sys.stderr,
    )
    print("fps per repeat: " + ", ".join(f"{r:.0f}" for r in rates))
    # Frames per second of this thread's CPU time: less sensitive to other processes on a loaded machine.
    print(f"segment_fps_cpu_time {statistics.median(cpu_rates):.0f}")
    print(f"segment_fps {statistics.median(rates):.0f}")
    return 0
