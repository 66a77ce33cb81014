"""Seeded procedural content: grid cities (`generators:`) and tree scatters (`tree_groups:`).

Both expand into the plain specs of ssa_sim.world.schema, so the rest of the code sees one kind of box
and one kind of tree whatever made them.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.rng import child_rng
from ssa_sim.world.schema import BoxSpec, CityBlocksSpec, TreeGroupSpec, TreeSpec


def _inside_any(
    x0: float, y0: float, x1: float, y1: float, rects: list[tuple[float, float, float, float]]
) -> bool:
    return any(x0 < r[2] and x1 > r[0] and y0 < r[3] and y1 > r[1] for r in rects)


def expand_city_blocks(spec: CityBlocksSpec) -> tuple[list[BoxSpec], list[TreeSpec]]:
    """Buildings (one per lot) and optional street trees of a grid city.

    Each block is split into `lots_per_side` (random in range) lots along x and two rows along y; each
    lot gets a building set back from the lot edges, its height log-uniform in `height_m` (a fraction
    `tall_fraction` of them in `tall_height_m`), or stays empty with probability `empty_fraction`.
    """
    rng = child_rng(spec.seed, f"world.generator.{spec.name}")
    boxes: list[BoxSpec] = []
    trees: list[TreeSpec] = []
    pitch = spec.block_m + spec.street_m
    ox, oy = spec.origin
    for bi in range(spec.blocks[0]):
        for bj in range(spec.blocks[1]):
            bx0 = ox + spec.street_m / 2 + bi * pitch
            by0 = oy + spec.street_m / 2 + bj * pitch
            nx = int(rng.integers(spec.lots_per_side[0], spec.lots_per_side[1] + 1))
            ny = 2
            lw, ld = spec.block_m / nx, spec.block_m / ny
            for li in range(nx):
                for lj in range(ny):
                    # Draw every random number whether or not the lot is used, so excluding a region
                    # does not reshuffle the rest of the city.
                    u_empty, u_tall, u_h, u_mat, u_w, u_d, u_tree = rng.random(7)
                    x0, y0 = bx0 + li * lw, by0 + lj * ld
                    if _inside_any(x0, y0, x0 + lw, y0 + ld, spec.exclude):
                        continue
                    if u_tree < spec.street_trees and lj in (0, ny - 1):
                        ty = y0 - spec.street_m * 0.25 if lj == 0 else y0 + ld + spec.street_m * 0.25
                        h = 7.0 + 6.0 * u_w
                        trees.append(
                            TreeSpec(
                                name=f"{spec.name}_t{bi}_{bj}_{li}_{lj}",
                                x=x0 + lw / 2,
                                y=ty,
                                height=h,
                                trunk_height=h * 0.35,
                                crown_radius=2.0 + 1.5 * u_d,
                            )
                        )
                    if u_empty < spec.empty_fraction:
                        continue
                    lo, hi = spec.tall_height_m if u_tall < spec.tall_fraction else spec.height_m
                    height = math.exp(math.log(lo) + u_h * (math.log(hi) - math.log(lo)))
                    w = max(lw - 2 * spec.setback_m, 4.0) * (0.75 + 0.25 * u_w)
                    d = max(ld - 2 * spec.setback_m, 4.0) * (0.7 + 0.3 * u_d)
                    # Buildings sit at the street front of their lot row.
                    cy = y0 + spec.setback_m + d / 2 if lj == 0 else y0 + ld - spec.setback_m - d / 2
                    boxes.append(
                        BoxSpec(
                            name=f"{spec.name}_b{bi}_{bj}_{li}_{lj}",
                            x=x0 + lw / 2,
                            y=cy,
                            w=w,
                            d=d,
                            height=round(height, 2),
                            material=spec.materials[int(u_mat * len(spec.materials))],
                        )
                    )
    return boxes, trees


def expand_tree_group(spec: TreeGroupSpec, world_seed: int) -> list[TreeSpec]:
    """`count` trees scattered uniformly in the region, at least `min_spacing_m` apart (rejection)."""
    rng = child_rng(world_seed, f"world.tree_group.{spec.name}")
    x0, y0, x1, y1 = spec.region
    pts: list[tuple[float, float]] = []
    trees: list[TreeSpec] = []
    attempts = 0
    while len(trees) < spec.count and attempts < spec.count * 50:
        attempts += 1
        x, y = float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))
        if spec.min_spacing_m > 0 and pts:
            a = np.asarray(pts)
            if np.min(np.hypot(a[:, 0] - x, a[:, 1] - y)) < spec.min_spacing_m:
                continue
        h = float(rng.uniform(*spec.height_m))
        frac = float(rng.uniform(*spec.crown_fraction))
        cr = float(rng.uniform(*spec.crown_radius_m))
        pts.append((x, y))
        trees.append(
            TreeSpec(
                name=f"{spec.name}_{len(trees)}",
                x=x,
                y=y,
                height=h,
                trunk_height=h * (1 - frac),
                crown_radius=cr,
                trunk_radius=min(0.12 + 0.025 * h, cr * 0.5),
                colour=spec.colour,
            )
        )
    return trees
