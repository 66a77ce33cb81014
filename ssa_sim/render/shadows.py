"""Sun shadows of the obstacles, baked into the ground albedo map for one sky preset.

On flat ground the shadow of a box is the convex hull of its footprint and of its roof outline moved
along the sun's rays down to the ground; a cylinder's likewise; a tree crown casts its outline moved by
the crown's height. A shadowed texel keeps only the sky light: its brightness is multiplied by
sky / (sky + sun * sin(elevation)), the ratio the baked lighting gives a lit and an unlit ground.
Walls are not shadowed by their neighbours (that would need per-vertex visibility).
"""

from __future__ import annotations

import cv2
import numpy as np

from ssa_sim.world.collision import Compound, Ellipsoid


def shadow_factor(sun_dir: np.ndarray, sun_light: float, sky_light: float) -> float:
    """Brightness of shadowed ground relative to sunlit ground (1 = no visible shadow)."""
    lit = sky_light + sun_light * max(float(sun_dir[2]), 0.0)
    return sky_light / lit if lit > 0 else 1.0


def bake_shadows(
    ground_map: np.ndarray,
    region: tuple[float, float, float, float],
    world,
    sun_dir: np.ndarray,
    factor: float,
) -> np.ndarray:
    """A copy of `ground_map` (S, S, 3 uint8, row 0 north) darkened where the obstacles' shadows fall."""
    sun = np.asarray(sun_dir, float)
    if factor >= 0.999 or sun[2] <= 0.02:
        return ground_map
    s = ground_map.shape[0]
    x0, y0, x1, y1 = region
    px = s / (x1 - x0)
    # horizontal shift of a point at height h along the ray towards the ground: -h * sun_xy / sun_z
    shift = -sun[:2] / sun[2]
    mask = np.zeros((s, s), np.uint8)
    for name, poly, top in world.footprints():
        o = world.obstacle(name)
        p = o.primitive
        if isinstance(p, Compound):  # tree: the crown's outline at the crown centre's height
            e = next(q for q in p.parts if isinstance(q, Ellipsoid))
            pts = poly + shift * e.cz
        else:
            pts = np.concatenate([poly, poly + shift * top])
        hull = cv2.convexHull(
            np.stack([(pts[:, 0] - x0) * px, (y1 - pts[:, 1]) * px], axis=1).astype(np.float32)
        )
        cv2.fillPoly(mask, [np.round(hull).astype(np.int32)], 255)
    soft = cv2.GaussianBlur(mask, (0, 0), max(0.6, 0.4 * px)).astype(np.float32) / 255.0
    gain = 1.0 - (1.0 - factor) * soft
    return np.clip(ground_map.astype(np.float32) * gain[..., None] + 0.5, 0, 255).astype(np.uint8)
