"""Commands of the render package: `view`, `flythrough`, `render-set`, `compare-sets`, `bench render|collide|camera`."""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

from ssa_sim.render.flight_path import DEFAULT_WORLD, flight_path
from ssa_sim.render.sky_presets import PRESETS


def _sky_help(lead: str = "sky preset", random: bool = False) -> str:
    """`lead`: the preset names (read from PRESETS when the parser is built, so the list never goes stale)."""
    extra = ", or random (one draw per frame from the seed)" if random else ""
    return f"{lead}: {', '.join(PRESETS)}{extra}"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("view", help="render one onboard-camera frame of a world (and its sky mask)")
    p.add_argument("world", help="world YAML file")
    p.add_argument(
        "--pose",
        required=True,
        metavar="X,Y,Z,ROLL,PITCH,YAW",
        help="body position (ENU, m) and attitude (degrees; yaw from north, clockwise); "
        "write --pose=-100,... when X is negative",
    )
    p.add_argument("--out", required=True, help="output PNG of the camera image")
    p.add_argument("--mask", help="also write the ground-truth sky mask (PNG, 255 = sky)")
    p.add_argument("--sky", default="clear", help=_sky_help())
    p.add_argument("--seed", type=int, default=0, help="seed of the sky (clouds)")
    p.add_argument("--scale", type=int, default=1, help="upscale the written image by this factor (nearest)")
    p.set_defaults(func=_view)

    f = sub.add_parser("flythrough", help="render a short fly-through of a world to an MP4 and a few PNGs")
    f.add_argument(
        "world", nargs="?", default=str(DEFAULT_WORLD), help="world YAML file (default: the campus)"
    )
    f.add_argument("--out", default="results/flythrough", help="output folder (written atomically)")
    f.add_argument("--seconds", type=float, default=8.0, help="length of the video at 30 frames/s")
    f.add_argument("--sky", default="scattered", help=_sky_help())
    f.add_argument("--seed", type=int, default=0)
    f.set_defaults(func=_flythrough)

    r = sub.add_parser(
        "render-set", help="labelled frames from random flyable poses, as a mask folder (images/, masks/)"
    )
    r.add_argument("world", help="world YAML file")
    r.add_argument("--frames", type=int, required=True, help="number of frames (1..100000)")
    r.add_argument("--out", required=True, help="output mask folder (written atomically)")
    r.add_argument("--camera", default="ideal", help="camera-effects preset: ideal, uav_cmos, analog_link")
    r.add_argument("--sky", default="random", help=_sky_help(random=True))
    r.add_argument("--seed", type=int, default=0)
    r.set_defaults(func=_render_set)

    c = sub.add_parser("compare-sets", help="realism score: feature distance between two mask folders")
    c.add_argument("a", help="mask folder A (images/, masks/)")
    c.add_argument("b", help="mask folder B")
    c.add_argument("--top", type=int, default=5, help="also list the N (class, feature) pairs farthest apart")
    c.set_defaults(func=_compare_sets)


def register_bench(bench_sub: argparse._SubParsersAction) -> None:
    b = bench_sub.add_parser("render", help="camera frames/s (image + sky mask) along a path over a world")
    b.add_argument("--world", default=str(DEFAULT_WORLD), help="world YAML file (default: the campus)")
    b.add_argument("--frames", type=int, default=600, help="frames per repeat")
    b.add_argument("--repeats", type=int, default=5, help="repeats; the median is reported")
    b.add_argument(
        "--sky", default="scattered", help=_sky_help("sky preset (scattered: clouds, the most work)")
    )
    b.set_defaults(func=_bench)

    c = bench_sub.add_parser("collide", help="world collision queries: microseconds per swept-sphere query")
    c.add_argument("--world", default=str(DEFAULT_WORLD), help="world YAML file (default: the campus)")
    c.add_argument("--queries", type=int, default=20000, help="queries per repeat")
    c.add_argument("--repeats", type=int, default=5)
    c.set_defaults(func=_bench_collide)

    e = bench_sub.add_parser(
        "camera", help="post-render camera model: ms per 160x120 frame (rendered frames)"
    )
    e.add_argument("--camera", default="uav_cmos", help="camera-effects preset")
    e.add_argument("--frames", type=int, default=300, help="frames per repeat (rendered once, before timing)")
    e.add_argument("--repeats", type=int, default=5, help="repeats; the median is reported")
    e.add_argument("--sky", default="scattered", help=_sky_help("sky preset of the rendered frames"))
    e.set_defaults(func=_bench_camera)


# ---- helpers -------------------------------------------------------------------------------------
def _parse_pose(text: str) -> tuple[list[float], float, float, float]:
    from ssa_sim.errors import InputError

    parts = text.split(",")
    try:
        vals = [float(v) for v in parts]
    except ValueError:
        raise InputError("--pose", None, f"expected six numbers X,Y,Z,ROLL,PITCH,YAW, got {text!r}") from None
    if len(vals) != 6 or not all(math.isfinite(v) for v in vals):
        raise InputError("--pose", None, f"expected six finite numbers X,Y,Z,ROLL,PITCH,YAW, got {text!r}")
    x, y, z, roll, pitch, yaw = vals
    return [x, y, z], math.radians(roll), math.radians(pitch), math.radians(yaw)


def _write_png(path: str | Path, img) -> None:
    import cv2

    from ssa_sim.atomic import atomic_file
    from ssa_sim.errors import InputError

    path = Path(path)
    if path.suffix.lower() != ".png":
        raise InputError(str(path), None, "output must be a .png file")
    with atomic_file(path) as tmp:
        if not cv2.imwrite(str(tmp), img):
            raise InputError(str(path), None, "could not write the image")


# ---- handlers ------------------------------------------------------------------------------------
def _view(args: argparse.Namespace) -> int:
    import cv2

    from ssa_sim.render.sky_presets import get_preset
    from ssa_sim.world import load_world

    pos, roll, pitch, yaw = _parse_pose(args.pose)
    get_preset(args.sky)
    world = load_world(args.world)  # bad input is reported before OpenGL is even imported
    from ssa_sim.render.renderer import get_renderer

    frame = get_renderer(world, sky=args.sky, seed=args.seed).render(pos, roll, pitch, yaw)
    k = max(int(args.scale), 1)
    rgb = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR)
    mask = frame.sky_mask.astype("uint8") * 255
    if k > 1:
        rgb = cv2.resize(rgb, None, fx=k, fy=k, interpolation=cv2.INTER_NEAREST)
        mask = cv2.resize(mask, None, fx=k, fy=k, interpolation=cv2.INTER_NEAREST)
    _write_png(args.out, rgb)
    if args.mask:
        _write_png(args.mask, mask)
    print(f"{args.out}: {world.name}, sky {args.sky}, sky fraction {frame.sky_fraction:.3f}")
    return 0


def _flythrough(args: argparse.Namespace) -> int:
    import cv2
    from tqdm import tqdm

    from ssa_sim.atomic import atomic_dir
    from ssa_sim.errors import InputError
    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import get_preset
    from ssa_sim.world import load_world

    if not (0 < args.seconds <= 600):
        raise InputError("--seconds", None, f"must be in (0, 600], got {args.seconds}")
    get_preset(args.sky)
    world = load_world(args.world)
    r = get_renderer(world, sky=args.sky, seed=args.seed)
    poses = flight_path(args.seconds)
    scale = 4
    w, h = r.camera.width * scale, r.camera.height * scale
    stills = set(range(0, len(poses), max(len(poses) // 4, 1)))
    with atomic_dir(args.out) as tmp:
        vw = cv2.VideoWriter(str(tmp / "flythrough.mp4"), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (w, h))
        if not vw.isOpened():
            raise RuntimeError("OpenCV could not open an mp4v video writer")
        try:
            for i, (p, roll, pitch, yaw) in enumerate(tqdm(poses, desc="flythrough", unit="frame")):
                f = r.render(p, roll, pitch, yaw)
                bgr = cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR)
                vw.write(cv2.resize(bgr, (w, h), interpolation=cv2.INTER_NEAREST))
                if i in stills:
                    cv2.imwrite(str(tmp / f"frame_{i:04d}.png"), bgr)
                    cv2.imwrite(str(tmp / f"frame_{i:04d}_mask.png"), f.sky_mask.astype("uint8") * 255)
        finally:
            vw.release()
    print(
        f"{args.out}/flythrough.mp4: {len(poses)} frames of {world.name} ({args.sky} sky) and {len(stills)} stills"
    )
    return 0


def _bench(args: argparse.Namespace) -> int:
    from ssa_sim.errors import InputError
    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import get_preset
    from ssa_sim.world import load_world

    if args.frames < 10 or args.repeats < 1:
        raise InputError("--frames", None, "need at least 10 frames and 1 repeat")
    get_preset(args.sky)
    world = load_world(args.world)
    r = get_renderer(world, sky=args.sky, seed=0)
    poses = flight_path(args.frames / 30.0)
    for p in poses[:30]:  # warm-up: shader compilation, buffer upload
        r.render(p[0], *p[1:])
    print(
        f"world {world.name}: {len(world.obstacles)} obstacles, {r.n_triangles} triangles; "
        f"{r.camera.width}x{r.camera.height}, sky {args.sky}; {args.frames} frames x {args.repeats}"
    )
    fps = []
    for k in range(args.repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        for p, roll, pitch, yaw in poses:
            r.render(p, roll, pitch, yaw)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        fps.append(len(poses) / wall)
        print(f"repeat {k + 1}: {fps[-1]:.1f} frames/s, {1e3 * cpu / len(poses):.3f} ms CPU per frame")
    print(f"render_fps {statistics.median(fps):.1f}")
    return 0


def _bench_collide(args: argparse.Namespace) -> int:
    """Steps of 30 m/s at 120 Hz (0.25 m) along a weaving line through the obstacles at 5-60 m."""
    import numpy as np

    from ssa_sim.errors import InputError
    from ssa_sim.world import load_world

    if args.queries < 100 or args.repeats < 1:
        raise InputError("--queries", None, "need at least 100 queries and 1 repeat")
    world = load_world(args.world)
    bb = (
        np.array([o.primitive.bbox_xy for o in world.obstacles])
        if world.obstacles
        else np.array([[-500, -500, 500, 500]])
    )
    x0, x1 = float(bb[:, 0].min()), float(bb[:, 2].max())
    yc = float((bb[:, 1].min() + bb[:, 3].max()) / 2)
    n = args.queries + 1
    x = x0 + np.arange(n) * 0.25
    x = x0 + (x - x0) % max(x1 - x0, 1.0)
    pts = np.stack(
        [x, yc + 60 * np.sin(np.arange(n) / 400.0), 5 + 55 * (0.5 + 0.5 * np.sin(np.arange(n) / 900.0))], 1
    )
    seg = [(tuple(a), tuple(b)) for a, b in zip(pts[:-1], pts[1:], strict=True)]
    us, hits = [], 0
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        hits = sum(1 for a, b in seg if world.collide_segment(a, b, 0.3) is not None)
        us.append(1e6 * (time.perf_counter() - t0) / len(seg))
    print(
        f"world {world.name}: {len(world.obstacles)} obstacles; {len(seg)} queries x {args.repeats}, {hits} hits per repeat"
    )
    print(f"collide_us {statistics.median(us):.2f}")
    return 0


def _camera_preset(name: str):
    from ssa_sim.render.camera_effects_config import parse_effects

    return parse_effects(name, "--camera")


def _render_set(args: argparse.Namespace) -> int:
    from ssa_sim.errors import InputError
    from ssa_sim.render.sky_presets import resolve_sky
    from ssa_sim.tools.render_set import render_set
    from ssa_sim.world import load_world

    if not (1 <= args.frames <= 100000):
        raise InputError("--frames", None, f"must be in 1..100000, got {args.frames}")
    effects = _camera_preset(args.camera)
    resolve_sky(args.sky, args.seed)  # an unknown preset is reported before anything is rendered
    world = load_world(args.world)
    info = render_set(world, args.out, args.frames, effects, args.sky, args.seed)
    skies = ", ".join(f"{k} {v}" for k, v in sorted(info["skies"].items()))
    print(f"{args.out}: {info['frames']} frames of {world.name}, camera {args.camera}, skies: {skies}")
    return 0


def _compare_sets(args: argparse.Namespace) -> int:
    from ssa_sim.errors import InputError
    from ssa_sim.tools.realism import CLASSES, FEATURE_IDS, distance_table, sample_folder
    from ssa_sim.vision.features.spec import FEATURE_NAMES

    a, b = sample_folder(args.a), sample_folder(args.b)
    try:
        table = distance_table(a, b)
    except ValueError as exc:
        raise InputError(args.a, None, str(exc)) from None
    pairs = sorted(
        ((float(table[c][j]), c, FEATURE_IDS[j]) for c in CLASSES for j in range(len(FEATURE_IDS))),
        reverse=True,
    )
    print(f"A {args.a}: {a.n_images} images ({len(a.sky)} sky / {len(a.non_sky)} non-sky pixels sampled)")
    print(f"B {args.b}: {b.n_images} images ({len(b.sky)} sky / {len(b.non_sky)} non-sky pixels sampled)")
    for c in CLASSES:
        print(f"{c}: mean {float(table[c].mean()):.4f}")
    for d, c, fid in pairs[: max(args.top, 0)]:
        print(f"  {c:8s} {fid:2d} {FEATURE_NAMES[fid]:14s} {d:.4f}")
    print(f"feature_distance {float(sum(table[c].mean() for c in CLASSES) / len(CLASSES)):.4f}")
    return 0


def _bench_camera(args: argparse.Namespace) -> int:
    """Median ms per frame of CameraEffects.apply on frames rendered along the fly-through path.

    The frames, depths and body rates (finite differences of the path's attitude) are prepared first;
    only apply() is timed, the way the loop calls it (one instance, in order, dt = 1/30 s).
    """
    import numpy as np

    from ssa_sim.errors import InputError
    from ssa_sim.render.camera_effects import CameraEffects
    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import get_preset
    from ssa_sim.world import load_world

    if args.frames < 10 or args.repeats < 1:
        raise InputError("--frames", None, "need at least 10 frames and 1 repeat")
    cfg = _camera_preset(args.camera)
    get_preset(args.sky)
    world = load_world(DEFAULT_WORLD)
    r = get_renderer(world, sky=args.sky, seed=0)
    poses = flight_path(args.frames / 30.0)
    frames = [r.render(p, roll, pitch, yaw) for p, roll, pitch, yaw in poses]
    att = np.array([[roll, pitch, yaw] for _, roll, pitch, yaw in poses])
    rates = np.gradient(
        np.unwrap(att, axis=0), 1.0 / 30.0, axis=0
    )  # Euler rates ~ body rates at small angles
    fx = CameraEffects(cfg, seed=0)
    fx.set_focal(r.camera.fx)
    print(
        f"camera {args.camera}: {len(frames)} frames {r.camera.width}x{r.camera.height} of {world.name} "
        f"({args.sky}) x {args.repeats}"
    )
    ms, cpu_ms = [], []
    for k in range(args.repeats):
        fx.reset(k)
        t0, c0 = time.perf_counter(), time.thread_time()
        for f, w in zip(frames, rates, strict=True):
            fx.apply(
                f.rgb,
                dt_s=1.0 / 30.0,
                body_rates_radps=(w[0], w[1], w[2]),
                velocity_body_mps=(25.0, 0.0, 0.0),
                depth_m=f.depth_m,
            )
        ms.append(1e3 * (time.perf_counter() - t0) / len(frames))
        cpu_ms.append(1e3 * (time.thread_time() - c0) / len(frames))
        print(f"repeat {k + 1}: {ms[-1]:.4f} ms per frame ({cpu_ms[-1]:.4f} ms CPU)")
    # this thread's CPU time: less sensitive to other processes on a loaded machine
    print(f"camera_ms_cpu_time {statistics.median(cpu_ms):.4f}")
    print(f"camera_ms {statistics.median(ms):.4f}")
    return 0
