"""Seeded procedural content: grid cities and obstacle courses (`generators:`), tree scatters (`tree_groups:`).

Both expand into the plain specs of ssa_sim.world.schema, so the rest of the code sees one kind of box
and one kind of tree whatever made them.
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.rng import child_rng
from ssa_sim.world.schema import (
    BoxSpec,
    CityBlocksSpec,
    CylinderSpec,
    ObstacleCourseSpec,
    TreeGroupSpec,
    TreeSpec,
)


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


def _gantry(name: str, x: float, top: float, thickness: float, span: float) -> list[BoxSpec]:
    """Two posts at y = +-span/2 and a beam across the x axis between them, its top at `top`."""
    post = {"w": 0.6, "d": 0.6, "height": round(top, 3), "material": "metal"}
    return [
        BoxSpec(name=f"{name}_post_s", x=x, y=-span / 2, **post),
        BoxSpec(name=f"{name}_post_n", x=x, y=span / 2, **post),
        BoxSpec(
            name=f"{name}_beam",
            x=x,
            y=0.0,
            w=0.4,
            d=span,
            height=round(thickness, 3),
            z0=round(top - thickness, 3),
            material="metal",
        ),
    ]


def expand_obstacle_course(spec: ObstacleCourseSpec) -> tuple[list[BoxSpec], list[CylinderSpec]]:
    """A gantry `gantry_from_end_m` from each end and `obstacles` random structures between them."""
    rng = child_rng(spec.seed, f"world.generator.{spec.name}")
    boxes: list[BoxSpec] = []
    cylinders: list[CylinderSpec] = []
    n = spec.name

    def beam_top() -> tuple[float, float]:
        return spec.flight_height_m + float(rng.uniform(*spec.beam_band_m)), float(
            rng.uniform(*spec.beam_thickness_m)
        )

    for i, x in enumerate((spec.gantry_from_end_m, spec.length_m - spec.gantry_from_end_m)):
        top, t = beam_top()
        boxes += _gantry(f"{n}_gantry{i}", x, top, t, span=float(rng.uniform(20.0, 40.0)))
    lo, hi = spec.gantry_from_end_m + 30.0, spec.length_m - spec.gantry_from_end_m - 30.0
    xs = np.sort(rng.uniform(lo, hi, spec.obstacles)) if hi > lo else np.zeros(0)
    for i, x in enumerate(xs):
        # Draw the same numbers for every kind, so one obstacle's kind does not reshuffle the rest.
        u_kind, u_y, u_h, u_w, u_d, u_yaw = rng.random(6)
        y = float((u_y - 0.5) * 24.0)  # on the line or beside it (the vehicle's view is 90 deg wide)
        name = f"{n}_o{i}"
        if u_kind < 0.35:  # a building
            h = 8.0 + 22.0 * u_h
            boxes.append(BoxSpec(name=name, x=float(x), y=y, w=10 + 20 * u_w, d=10 + 20 * u_d, height=round(h, 2),
                                 yaw_deg=round(90 * u_yaw, 1), material="brick"))  # fmt: skip
        elif u_kind < 0.55:  # a tower
            h = 30.0 + 40.0 * u_h
            boxes.append(BoxSpec(name=name, x=float(x), y=y, w=5 + 5 * u_w, d=5 + 5 * u_d, height=round(h, 2),
                                 yaw_deg=round(90 * u_yaw, 1), material="concrete"))  # fmt: skip
        elif u_kind < 0.8:  # a chimney
            cylinders.append(CylinderSpec(name=name, x=float(x), y=y, radius=round(0.8 + 1.2 * u_w, 2),
                                          height=round(20.0 + 40.0 * u_h, 2)))  # fmt: skip
        else:  # a gantry anywhere in height: some are met at a climbed height
            top = spec.flight_height_m + 25.0 * u_h
            boxes += _gantry(name, float(x), top, 0.3 + 0.3 * u_d, span=20.0 + 20.0 * u_w)
    return boxes, cylinders
