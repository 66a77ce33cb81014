"""Procedural, seeded surface textures (uint8 RGB images, top row = top of the storey).

Facade textures tile 4 bays x 4 storeys; the building's baked vertex colour multiplies them, so the
wall parts are near white (the building keeps its own colour) and the glass is dark. The GPU's mipmaps
average the windows away with distance, as a camera's optics do.
"""

from __future__ import annotations

import cv2
import numpy as np

from ssa_sim.render.geometry import FACADE_BANDS
from ssa_sim.rng import child_rng

CELL = 32  # texels per bay / storey
TILE = 4  # bays and storeys per texture tile


def _wall_noise(rng: np.random.Generator, size: int, amount: float) -> np.ndarray:
    n = rng.normal(0.0, 1.0, (size, size)).astype(np.float32)
    n = cv2.GaussianBlur(n, (0, 0), 0.8)
    return 1.0 + amount * n / max(float(n.std()), 1e-6)


def facade_texture(style: str, seed: int) -> np.ndarray:
    """(128, 128, 3) uint8 facade tile of `style` (office | residential | industrial)."""
    rng = child_rng(seed, f"render.texture.{style}")
    size = CELL * TILE
    img = np.ones((size, size, 3), np.float32)
    img *= _wall_noise(rng, size, 0.03 if style != "residential" else 0.06)[..., None]
    if style == "residential":
        # mortar courses of brick
        img[::3, :, :] *= 0.93
    if style == "industrial":
        # vertical cladding panels with seams
        seams = np.arange(size) % 8 == 0
        img[:, seams, :] *= 0.82
        img *= (1.0 + 0.04 * rng.uniform(-1, 1, (1, size // 8)).repeat(8, axis=1))[..., None]
    for i in range(TILE):  # storeys (rows, from the top)
        for j in range(TILE):  # bays
            y0, x0 = i * CELL, j * CELL
            if style == "office":
                wy0, wy1, wx0, wx1 = 5, 22, 2, 30  # ribbon windows, sill below
            elif style == "residential":
                wy0, wy1, wx0, wx1 = 7, 22, 8, 24
            else:  # industrial: a high strip of windows in some bays only
                if i != 0 or rng.random() < 0.4:
                    continue
                wy0, wy1, wx0, wx1 = 4, 12, 3, 29
            # glass: dark, slightly blue, reflecting a brighter sky at the top of the pane
            g = np.linspace(0.55, 0.28, wy1 - wy0, dtype=np.float32)[:, None, None]
            glass = g * np.array([0.78, 0.86, 1.0], np.float32) * rng.uniform(0.7, 1.25)
            if rng.random() < 0.25:  # drawn blinds: a lighter pane
                glass = glass * 0 + np.array([0.62, 0.6, 0.56], np.float32) * rng.uniform(0.8, 1.1)
            img[y0 + wy0 : y0 + wy1, x0 + wx0 : x0 + wx1] = glass
            # frame / mullion
            img[y0 + wy0 : y0 + wy1, x0 + (wx0 + wx1) // 2] *= 0.6
            img[y0 + wy0, x0 + wx0 : x0 + wx1] *= 0.75
            if style == "residential":
                img[y0 + wy1 : y0 + wy1 + 2, x0 + wx0 - 1 : x0 + wx1 + 1] = 0.9  # sill
    return (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8)


def facade_atlas(seed: int) -> np.ndarray:
    """The facade atlas: the styles of ssa_sim.render.geometry.FACADE_BANDS stacked top to bottom,
    each CELL * TILE texels square; the last band ("plain") is white. (len * 128, 128, 3) uint8."""
    bands = [
        facade_texture(s, seed) if s != "plain" else np.full((CELL * TILE, CELL * TILE, 3), 255, np.uint8)
        for s in FACADE_BANDS
    ]
    return np.concatenate(bands, axis=0)
