"""`render-set`: labelled frames from flyable poses, written as a mask folder (images/, masks/).

Poses (all from `child_rng(seed, "render_set.poses")`): position uniform over the world's obstacle
extent plus a 100 m margin, height uniform in [5, 200] m above the ground, roll uniform in +-45 deg,
pitch in +-20 deg, heading uniform; a pose is kept only when a 3 m sphere around it touches nothing and
it is at least 3 m above the geometry below (flyable). Each frame gets its own sky (`--sky random`:
one draw per frame through `resolve_sky`) and its own camera-effects stream (reset per frame: the
auto-exposure starts settled), with body rates and a forward speed typical of a small UAV for the
motion blur. The ground-truth mask is the renderer's (depth) mask through the camera's lens geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.rng import child_rng

HEIGHT_RANGE_M = (5.0, 200.0)
ROLL_MAX_RAD = math.radians(45.0)
PITCH_MAX_RAD = math.radians(20.0)
CLEARANCE_M = 3.0
MARGIN_M = 100.0
RATE_STD_RADPS = 0.25  # body-rate spread of a small UAV in gusty, manoeuvring flight
SPEED_RANGE_MPS = (12.0, 22.0)


@dataclass(frozen=True)
class Pose:
    position_enu: tuple[float, float, float]
    roll: float
    pitch: float
    yaw: float
    body_rates_radps: tuple[float, float, float]
    velocity_body_mps: tuple[float, float, float]


def world_extent(world) -> tuple[float, float, float, float]:
    """(x0, y0, x1, y1) of the obstacles' footprints plus a margin; +-500 m for an empty world."""
    if not world.obstacles:
        return (-500.0, -500.0, 500.0, 500.0)
    bb = np.array([o.primitive.bbox_xy for o in world.obstacles])
    return (
        float(bb[:, 0].min()) - MARGIN_M,
        float(bb[:, 1].min()) - MARGIN_M,
        float(bb[:, 2].max()) + MARGIN_M,
        float(bb[:, 3].max()) + MARGIN_M,
    )


def sample_poses(world, n: int, seed: int) -> list[Pose]:
    """n flyable poses (see the module docstring), the same for the same world and seed."""
    rng = child_rng(seed, "render_set.poses")
    x0, y0, x1, y1 = world_extent(world)
    out: list[Pose] = []
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > 200 * n + 1000:
            raise InputError("render-set", None, f"could not find {n} flyable poses in {world.name}")
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        z = rng.uniform(*HEIGHT_RANGE_M)
        roll = rng.uniform(-ROLL_MAX_RAD, ROLL_MAX_RAD)
        pitch = rng.uniform(-PITCH_MAX_RAD, PITCH_MAX_RAD)
        yaw = rng.uniform(-math.pi, math.pi)
        rates = tuple(float(v) for v in rng.normal(0.0, RATE_STD_RADPS, 3))
        speed = rng.uniform(*SPEED_RANGE_MPS)
        vel = (float(speed), float(rng.normal(0.0, 1.0)), float(rng.normal(0.0, 1.0)))
        if z < world.top_height_m(x, y, CLEARANCE_M) + CLEARANCE_M:
            continue
        if world.collide_point((x, y, z), CLEARANCE_M) is not None:
            continue
        out.append(Pose((float(x), float(y), float(z)), float(roll), float(pitch), float(yaw), rates, vel))
    return out


def render_set(
    world, out: str | Path, n: int, camera_effects, sky: str, seed: int, progress: bool = True
) -> dict:
    """Render n frames into `out` (atomically): images/frame_NNNN.png, masks/frame_NNNN.png, poses.csv."""
    import cv2
    from tqdm import tqdm

    from ssa_sim.atomic import atomic_dir
    from ssa_sim.render.camera_effects import CameraEffects
    from ssa_sim.render.renderer import get_renderer
    from ssa_sim.render.sky_presets import resolve_sky

    poses = sample_poses(world, n, seed)
    sky_rng = child_rng(seed, "render_set.sky")
    skies = [resolve_sky(sky, int(sky_rng.integers(2**31))) for _ in range(n)]
    fx = CameraEffects(camera_effects, seed)
    order = sorted(range(n), key=lambda i: (skies[i], i))  # one renderer per sky, built once
    rows = ["name,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,sky,sky_fraction"]
    rows_by_i: dict[int, str] = {}
    with atomic_dir(out) as tmp:
        (tmp / "images").mkdir()
        (tmp / "masks").mkdir()
        for i in tqdm(order, desc="render-set", unit="frame", disable=not progress):
            p = poses[i]
            r = get_renderer(world, sky=skies[i], seed=seed)
            fx.set_focal(r.camera.fx)
            frame = r.render(p.position_enu, p.roll, p.pitch, p.yaw)
            fx.reset(int(child_rng(seed, f"render_set.frame.{i}").integers(2**31)))
            rgb = fx.apply(
                frame.rgb,
                dt_s=1.0 / 30.0,
                body_rates_radps=p.body_rates_radps,
                velocity_body_mps=p.velocity_body_mps,
                depth_m=frame.depth_m,
            )
            mask = fx.warp_mask(frame.sky_mask)
            name = f"frame_{i:04d}"
            if not cv2.imwrite(str(tmp / "images" / f"{name}.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
                raise InputError(str(out), None, "could not write an image")
            cv2.imwrite(str(tmp / "masks" / f"{name}.png"), mask.astype(np.uint8) * 255)
            x, y, z = p.position_enu
            rows_by_i[i] = (
                f"{name},{x:.3f},{y:.3f},{z:.3f},{p.roll:.5f},{p.pitch:.5f},{p.yaw:.5f},{skies[i]},{float(mask.mean()):.4f}"
            )
        rows += [rows_by_i[i] for i in range(n)]
        (tmp / "poses.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    counts: dict[str, int] = {}
    for s in skies:
        counts[s] = counts.get(s, 0) + 1
    return {"frames": n, "skies": counts}
