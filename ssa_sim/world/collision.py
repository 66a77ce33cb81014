"""Analytic swept-sphere collision against the world's primitives, with a coarse 2-D grid prefilter.

The loop asks about one short segment per physics step (120 Hz), so everything here is scalar pure
Python on floats: for a handful of candidates that beats numpy's per-call overhead by far.

A sphere of radius r swept from p0 to p1 is tested against each primitive grown by r:
- box: an oriented (yaw-only) box grown by r on every side (slab test); conservative near edges and
  corners by at most r*(sqrt(3)-1), i.e. a few centimetres for a vehicle body;
- cylinder: radius + r, height range grown by r (flat caps);
- ellipsoid (tree crown): semi-axes grown by r;
- ground: the plane z = r.
The result is the fraction t in [0, 1] of the segment where the sphere first touches (0 if it already
overlaps at p0). Nothing thin can be skipped: the segment is tested as a whole, not sampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Hit:
    """A contact: `obstacle` is the obstacle's name ("ground" for the ground), `point` the sphere centre
    at first contact (ENU, m), `fraction` its position along the queried segment (0 = start)."""

    obstacle: str
    point: np.ndarray
    fraction: float


def _slab(o: float, d: float, lo: float, hi: float, t0: float, t1: float) -> tuple[float, float]:
    """Clip the parameter interval [t0, t1] of o + t d to lo <= . <= hi (t1 < t0 means empty)."""
    if d == 0.0:
        if o < lo or o > hi:
            return 1.0, 0.0
        return t0, t1
    inv = 1.0 / d
    a = (lo - o) * inv
    b = (hi - o) * inv
    if a > b:
        a, b = b, a
    return (a if a > t0 else t0), (b if b < t1 else t1)


class Primitive:
    """Base: name, kind, xy bounding box (for the grid) and top height."""

    name: str
    kind: str
    top_m: float
    bbox_xy: tuple[float, float, float, float]

    def sweep(self, p0: tuple[float, float, float], d: tuple[float, float, float], r: float) -> float | None:
        raise NotImplementedError

    def footprint_distance(self, x: float, y: float) -> float:
        """Horizontal distance from (x, y) to the footprint (0 inside)."""
        raise NotImplementedError


class OrientedBox(Primitive):
    """Box with footprint centre (cx, cy), half sizes (hw, hd) along its local axes, yaw clockwise."""

    def __init__(
        self,
        name: str,
        kind: str,
        cx: float,
        cy: float,
        hw: float,
        hd: float,
        yaw: float,
        z0: float,
        z1: float,
    ):
        self.name, self.kind = name, kind
        self.cx, self.cy, self.hw, self.hd, self.z0, self.z1 = cx, cy, hw, hd, z0, z1
        self.top_m = z1
        # Local axes in ENU: yaw rotates clockwise seen from above, like a heading.
        self.ex = (math.cos(yaw), -math.sin(yaw))
        self.ey = (math.sin(yaw), math.cos(yaw))
        corners = self.corners()
        self.bbox_xy = (
            min(c[0] for c in corners),
            min(c[1] for c in corners),
            max(c[0] for c in corners),
            max(c[1] for c in corners),
        )

    def corners(self) -> list[tuple[float, float]]:
        (ax, ay), (bx, by) = self.ex, self.ey
        out = []
        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):  # counter-clockwise for yaw = 0
            out.append(
                (
                    self.cx + sx * self.hw * ax + sy * self.hd * bx,
                    self.cy + sx * self.hw * ay + sy * self.hd * by,
                )
            )
        return out

    def _local(self, x: float, y: float) -> tuple[float, float]:
        dx, dy = x - self.cx, y - self.cy
        return dx * self.ex[0] + dy * self.ex[1], dx * self.ey[0] + dy * self.ey[1]

    def sweep(self, p0, d, r):
        lx, ly = self._local(p0[0], p0[1])
        dlx = d[0] * self.ex[0] + d[1] * self.ex[1]
        dly = d[0] * self.ey[0] + d[1] * self.ey[1]
        t0, t1 = _slab(p0[2], d[2], self.z0 - r, self.z1 + r, 0.0, 1.0)
        if t0 > t1:
            return None
        t0, t1 = _slab(lx, dlx, -self.hw - r, self.hw + r, t0, t1)
        if t0 > t1:
            return None
        t0, t1 = _slab(ly, dly, -self.hd - r, self.hd + r, t0, t1)
        return t0 if t0 <= t1 else None

    def footprint_distance(self, x, y):
        lx, ly = self._local(x, y)
        qx = max(abs(lx) - self.hw, 0.0)
        qy = max(abs(ly) - self.hd, 0.0)
        return math.hypot(qx, qy)


class VerticalCylinder(Primitive):
    def __init__(self, name: str, kind: str, cx: float, cy: float, radius: float, z0: float, z1: float):
        self.name, self.kind = name, kind
        self.cx, self.cy, self.radius, self.z0, self.z1 = cx, cy, radius, z0, z1
        self.top_m = z1
        self.bbox_xy = (cx - radius, cy - radius, cx + radius, cy + radius)

    def sweep(self, p0, d, r):
        t0, t1 = _slab(p0[2], d[2], self.z0 - r, self.z1 + r, 0.0, 1.0)
        if t0 > t1:
            return None
        ox, oy = p0[0] - self.cx, p0[1] - self.cy
        rr = self.radius + r
        a = d[0] * d[0] + d[1] * d[1]
        c = ox * ox + oy * oy - rr * rr
        if a == 0.0:
            return t0 if c <= 0.0 else None
        b = ox * d[0] + oy * d[1]
        disc = b * b - a * c
        if disc < 0.0:
            return None
        s = math.sqrt(disc)
        lo, hi = (-b - s) / a, (-b + s) / a
        t0, t1 = max(t0, lo), min(t1, hi)
        return t0 if t0 <= t1 else None

    def footprint_distance(self, x, y):
        return max(math.hypot(x - self.cx, y - self.cy) - self.radius, 0.0)


class Ellipsoid(Primitive):
    """Axis-aligned spheroid: horizontal semi-axis a, vertical semi-axis b, centre (cx, cy, cz)."""

    def __init__(self, name: str, kind: str, cx: float, cy: float, cz: float, a: float, b: float):
        self.name, self.kind = name, kind
        self.cx, self.cy, self.cz, self.a, self.b = cx, cy, cz, a, b
        self.top_m = cz + b
        self.bbox_xy = (cx - a, cy - a, cx + a, cy + a)

    def sweep(self, p0, d, r):
        ia, ib = 1.0 / (self.a + r), 1.0 / (self.b + r)
        ox, oy, oz = (p0[0] - self.cx) * ia, (p0[1] - self.cy) * ia, (p0[2] - self.cz) * ib
        dx, dy, dz = d[0] * ia, d[1] * ia, d[2] * ib
        c = ox * ox + oy * oy + oz * oz - 1.0
        if c <= 0.0:
            return 0.0
        a = dx * dx + dy * dy + dz * dz
        if a == 0.0:
            return None
        b = ox * dx + oy * dy + oz * dz
        disc = b * b - a * c
        if disc < 0.0:
            return None
        t = (-b - math.sqrt(disc)) / a
        return t if 0.0 <= t <= 1.0 else None

    def footprint_distance(self, x, y):
        return max(math.hypot(x - self.cx, y - self.cy) - self.a, 0.0)


class Compound(Primitive):
    """Several primitives that make one named obstacle (a tree: trunk + crown)."""

    def __init__(self, name: str, kind: str, parts: list[Primitive]):
        self.name, self.kind, self.parts = name, kind, parts
        self.top_m = max(p.top_m for p in parts)
        self.bbox_xy = (
            min(p.bbox_xy[0] for p in parts),
            min(p.bbox_xy[1] for p in parts),
            max(p.bbox_xy[2] for p in parts),
            max(p.bbox_xy[3] for p in parts),
        )

    def sweep(self, p0, d, r):
        best = None
        for p in self.parts:
            t = p.sweep(p0, d, r)
            if t is not None and (best is None or t < best):
                best = t
        return best

    def footprint_distance(self, x, y):
        return min(p.footprint_distance(x, y) for p in self.parts)


class CollisionGrid:
    """Uniform 2-D grid of cells (size `cell_m`) listing the primitives whose xy box touches each cell.

    Each cell also keeps the highest top in it, so a segment above every top in its cells (cruise
    altitude) is answered after one comparison per cell.
    """

    def __init__(self, prims: list[Primitive], cell_m: float = 25.0):
        self.cell_m = cell_m
        self.inv = 1.0 / cell_m
        cells: dict[tuple[int, int], list[Primitive]] = {}
        for p in prims:
            x0, y0, x1, y1 = p.bbox_xy
            for i in range(math.floor(x0 * self.inv), math.floor(x1 * self.inv) + 1):
                for j in range(math.floor(y0 * self.inv), math.floor(y1 * self.inv) + 1):
                    cells.setdefault((i, j), []).append(p)
        self.cells = {k: (max(p.top_m for p in v), tuple(v)) for k, v in cells.items()}

    def candidates(self, x0: float, y0: float, x1: float, y1: float, zmin: float) -> list[Primitive]:
        """Primitives in cells overlapping the rectangle, skipping cells whose top is below zmin."""
        inv = self.inv
        i0, i1 = math.floor(x0 * inv), math.floor(x1 * inv)
        j0, j1 = math.floor(y0 * inv), math.floor(y1 * inv)
        cells = self.cells
        if i0 == i1 and j0 == j1:  # the usual case for a physics step
            c = cells.get((i0, j0))
            return list(c[1]) if c is not None and c[0] >= zmin else []
        out: dict[int, Primitive] = {}
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                c = cells.get((i, j))
                if c is not None and c[0] >= zmin:
                    for p in c[1]:
                        out[id(p)] = p
        return list(out.values())

    def ncells(self, x0: float, y0: float, x1: float, y1: float) -> int:
        return (math.floor(x1 * self.inv) - math.floor(x0 * self.inv) + 1) * (
            math.floor(y1 * self.inv) - math.floor(y0 * self.inv) + 1
        )


def sweep_world(grid: CollisionGrid, p0, p1, r: float, ground: bool = True) -> Hit | None:
    """First contact of a sphere of radius r swept from p0 to p1 (ENU), or None."""
    x0, y0, z0 = float(p0[0]), float(p0[1]), float(p0[2])
    x1, y1, z1 = float(p1[0]), float(p1[1]), float(p1[2])
    r = float(r)
    d = (x1 - x0, y1 - y0, z1 - z0)
    best_t, best_name = None, None
    if ground:
        if z0 <= r:
            best_t, best_name = 0.0, "ground"
        elif z1 <= r:
            best_t, best_name = (z0 - r) / (z0 - z1), "ground"
    if best_t != 0.0:
        cands = grid.candidates(
            min(x0, x1) - r, min(y0, y1) - r, max(x0, x1) + r, max(y0, y1) + r, min(z0, z1) - r
        )
        for p in cands:
            t = p.sweep((x0, y0, z0), d, r)
            if t is not None and (best_t is None or t < best_t):
                best_t, best_name = t, p.name
    if best_t is None:
        return None
    return Hit(best_name, np.array([x0 + best_t * d[0], y0 + best_t * d[1], z0 + best_t * d[2]]), best_t)
