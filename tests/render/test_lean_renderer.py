"""The lean frame path (ssa_sim.render.gl_lean) against pyrender's, pixel for pixel.

The oracle (pyrender_reference) draws the Renderer's own Primitives with pyrender, so every
comparison is of the same geometry, textures and sky, through the two ways of drawing it.
"""

import math
import zlib
from pathlib import Path

import numpy as np
import pytest
from pyrender_reference import reference

from ssa_sim.render.camera import CameraModel
from ssa_sim.render.flight_path import flight_path
from ssa_sim.render.renderer import Renderer, get_renderer
from ssa_sim.render.sky_presets import PRESETS
from ssa_sim.world import World, load_world
from ssa_sim.world.schema import WorldSpec

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
WORLD_FILES = sorted(p.name for p in WORLDS.glob("*.yaml"))


@pytest.fixture(scope="module")
def worlds() -> dict[str, World]:
    return {name: load_world(WORLDS / name) for name in WORLD_FILES}


def random_poses(world: World, n: int, seed: int) -> list[tuple[list[float], float, float, float]]:
    """Body poses over the world's obstacles: low and high, banked, pitched, any heading, plus the
    awkward ones (at the ground, straight down, straight up, inside an obstacle, far outside)."""
    rng = np.random.default_rng(seed)
    if world.obstacles:
        bb = np.array([o.primitive.bbox_xy for o in world.obstacles])
        lo, hi = bb[:, :2].min(axis=0) - 50, bb[:, 2:].max(axis=0) + 50
    else:
        lo, hi = np.array([-300.0, -300.0]), np.array([300.0, 300.0])
    poses = []
    for _ in range(n):
        x, y = rng.uniform(lo, hi)
        z = float(rng.choice([rng.uniform(0.5, 15.0), rng.uniform(15.0, 150.0)]))
        poses.append(
            (
                [float(x), float(y), z],
                math.radians(rng.uniform(-50, 50)),
                math.radians(rng.uniform(-40, 30)),
                math.radians(rng.uniform(0, 360)),
            )
        )
    c = (lo + hi) / 2
    poses += [
        ([float(c[0]), float(c[1]), 0.2], 0.0, 0.0, 0.3),  # at the ground
        ([float(c[0]), float(c[1]), 80.0], 0.0, math.radians(-89.0), 1.0),  # straight down
        ([float(c[0]), float(c[1]), 20.0], 0.0, math.radians(89.0), 2.0),  # straight up
        ([5500.0, -5000.0, 40.0], 0.0, 0.05, math.radians(315)),  # near the ground's edge, looking in
        ([float(c[0]), float(c[1]), 3000.0], 0.4, -1.2, 0.0),  # high above, oblique
    ]
    if world.obstacles:
        o = world.obstacles[0].primitive.bbox_xy
        poses.append(([(o[0] + o[2]) / 2, (o[1] + o[3]) / 2, 1.0], 0.0, 0.0, 0.0))  # inside an obstacle
    return poses


def assert_same_frames(r: Renderer, poses) -> int:
    """Render every pose with `r` and its pyrender oracle; assert identical rgb, mask and depth. Returns
    the number of pixels compared that were geometry (so a test cannot pass on empty frames)."""
    geometry_px = 0
    for i, (p, roll, pitch, yaw) in enumerate(poses):
        a = r.render(p, roll, pitch, yaw)
        b = reference(r).render(p, roll, pitch, yaw)
        where = f"pose {i} {p} roll {roll:.3f} pitch {pitch:.3f} yaw {yaw:.3f}"
        assert np.array_equal(a.sky_mask, b.sky_mask), (
            f"{where}: masks differ in {(a.sky_mask != b.sky_mask).sum()} px"
        )
        if not np.array_equal(a.rgb, b.rgb):
            d = np.abs(a.rgb.astype(int) - b.rgb.astype(int))
            raise AssertionError(
                f"{where}: images differ in {(d.max(axis=2) > 0).sum()} px, by up to {d.max()}"
            )
        assert np.array_equal(a.depth_m, b.depth_m), f"{where}: depth differs"
        geometry_px += int((~a.sky_mask).sum())
    return geometry_px


@pytest.mark.parametrize("sky", sorted(PRESETS))
@pytest.mark.parametrize("world_file", WORLD_FILES)
def test_lean_frames_equal_pyrender_frames(worlds, world_file: str, sky: str):
    world = worlds[world_file]
    r = Renderer(world, CameraModel(), sky, seed=3)
    poses = random_poses(world, 14, seed=zlib.crc32(f"{world_file}/{sky}".encode()))
    n = len(poses)
    geometry_px = assert_same_frames(r, poses)
    assert geometry_px > 0.2 * n * 160 * 120  # most frames show ground or obstacles
    r.close()


def test_lean_equals_pyrender_along_the_benchmark_path(worlds):
    # the frames `bench render` times: the campus, scattered clouds, 25 m/s over the simple path
    r = Renderer(worlds["tudelft_campus.yaml"], CameraModel(), "scattered", seed=0)
    path = flight_path(8.0)[::4]
    assert_same_frames(r, [(list(p), roll, pitch, yaw) for p, roll, pitch, yaw in path])
    r.close()


def test_other_cameras_equal(worlds):
    world = worlds["city_blocks.yaml"]
    for cam in (
        CameraModel(width=96, height=72, hfov_rad=math.radians(60), tilt_rad=math.radians(12)),
        CameraModel(width=320, height=240, near_m=0.5, far_m=3000.0),
    ):
        r = Renderer(world, cam, "clear", seed=0)
        frame = r.render([0.0, 0.0, 30.0], 0.0, 0.0, 0.0)
        assert frame.rgb.shape == (cam.height, cam.width, 3)
        assert_same_frames(r, random_poses(world, 6, seed=cam.width))
        r.close()


def test_two_sided_meshes_equal(tmp_path):
    # a mesh file goes into the two-sided batch: a third draw with culling off
    import trimesh

    trimesh.creation.box(extents=(20, 20, 30)).export(tmp_path / "block.stl")
    spec = WorldSpec.model_validate(
        {
            "name": "meshes",
            "boxes": [{"name": "b", "x": 40, "y": 80, "w": 20, "d": 30, "height": 25}],
            "meshes": [{"name": "m", "file": "block.stl", "x": 0, "y": 60, "z": 15}],
        }
    )
    world = World.from_spec(spec, tmp_path / "w.yaml", base_dir=tmp_path)
    r = Renderer(world, CameraModel(), "low_sun", seed=0)
    assert len(r._prims) == 3
    px = assert_same_frames(
        r,
        [
            ([0.0, 0.0, 15.0], 0.0, 0.0, 0.0),
            ([0.0, 60.0, 15.0], 0.0, 0.0, 0.0),
            ([30.0, 20.0, 40.0], 0.3, -0.4, 5.8),
        ],
    )
    assert px > 0
    r.close()


def test_ground_is_drawn_last_only_where_that_is_exact(worlds):
    # near the ground's edge the inner square's far corner lies beyond the far plane: there the
    # ground is drawn first, as pyrender does; elsewhere last. Both give pyrender's pixels.
    r = Renderer(worlds["tudelft_campus.yaml"], CameraModel(), "clear", seed=0)
    r.render([0.0, 130.0, 40.0], 0.0, 0.0, math.radians(90))
    lean = r._lean
    assert lean.deferred_frames == 1
    edge = [
        ([5900.0, 5900.0, 30.0], 0.0, 0.0, math.radians(225)),
        ([5900.0, 5900.0, 300.0], 0.0, -0.3, math.radians(225)),
    ]
    assert_same_frames(r, edge)
    assert lean.deferred_frames == 1  # neither edge view was deferred
    assert_same_frames(r, [([-300.0, 100.0, 25.0], 0.1, -0.2, 1.0)])
    assert lean.deferred_frames == 2
    r.close()


def test_backends_interleave_in_one_context(worlds):
    # pyrender changes GL state and leaves the context released; the lean path must not care
    world = worlds["park.yaml"]
    lean = Renderer(world, CameraModel(), "overcast", seed=1)
    ref = reference(Renderer(world, CameraModel(), "overcast", seed=1))
    poses = random_poses(world, 4, seed=7)
    for p, roll, pitch, yaw in poses:
        a = lean.render(p, roll, pitch, yaw)
        b = ref.render(p, roll, pitch, yaw)
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.sky_mask, b.sky_mask)
    lean.close()


def test_frames_do_not_share_buffers(worlds):
    r = Renderer(worlds["tudelft_campus.yaml"], CameraModel(), "clear", seed=0)
    f1 = r.render([-600.0, 130.0, 30.0], 0.0, 0.0, math.radians(90))
    keep = f1.rgb.copy(), f1.depth_m.copy(), f1.sky_mask.copy()
    f2 = r.render([0.0, 130.0, 60.0], 0.2, -0.3, math.radians(270))
    assert not np.array_equal(f1.rgb, f2.rgb)
    assert (
        np.array_equal(f1.rgb, keep[0])
        and np.array_equal(f1.depth_m, keep[1])
        and np.array_equal(f1.sky_mask, keep[2])
    )
    r.close()


def test_close_then_render_again(worlds):
    r = Renderer(worlds["open_field.yaml"], CameraModel(), "clear", seed=0)
    first = r.render([0.0, 0.0, 10.0], 0.0, 0.1, 0.0)
    r.close()
    r.close()  # twice is harmless
    again = r.render([0.0, 0.0, 10.0], 0.0, 0.1, 0.0)  # rebuilt on demand
    assert np.array_equal(first.rgb, again.rgb) and np.array_equal(first.depth_m, again.depth_m)
    r.close()


def test_cache_eviction_frees_and_keeps_working(worlds):
    world = worlds["park.yaml"]
    rs = [get_renderer(world, CameraModel(), "clear", seed=s) for s in range(6)]  # two evicted
    frames = [r.render([0.0, 0.0, 20.0], 0.0, 0.0, 0.0) for r in rs]
    assert all(np.array_equal(frames[0].sky_mask, f.sky_mask) for f in frames)
    assert rs[0]._lean is not None  # the evicted one rebuilds when still used
