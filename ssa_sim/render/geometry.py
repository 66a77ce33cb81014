"""Render geometry of a World: a few merged, indexed triangle batches, one per surface texture.

Built here, on the render floor, from the world's obstacles and materials (ssa_sim.world holds only
the obstacles and their collision primitives and never builds meshes for drawing).

Faces of different orientation never share vertices, so per-face lighting can be baked into vertex
colours (see `Batch.lit_colours`) and the whole scene drawn with pyrender's FLAT (unlit) shader in one
draw call per batch. Triangle counts are kept small on purpose: llvmpipe pays ~0.3 us per visible
triangle, so detail lives in textures, not in geometry. Batches:
- "ground": one textured square over the obstacles (an albedo map: fields, grass, paved areas),
- "main": everything else, textured with the facade atlas: facades in their style's band (windows at
  their real size: the material's bay and storey), roofs, chimneys, trees and the far ground ring at
  a plain white point of the atlas (vertex colour only),
- "double": mesh files (unknown winding: drawn two-sided; same atlas).
pyrender costs ~0.1 ms per primitive per frame, hence so few batches.

Each vertex carries its albedo (sRGB 0..1), normal, texture coordinates and an ambient-occlusion factor
(darker at the foot of chimneys and under tree crowns), so relighting for another sky is one cheap pass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.rng import child_rng

BATCHES = ("ground", "main", "double")

# The facade atlas (ssa_sim.render.textures.facade_atlas): one texture, bands stacked in v, each band a
# tile of TILE_BAYS x TILE_STOREYS windows that repeats in u; the last band is plain white, sampled at a
# constant point by untextured surfaces (roofs, chimneys, trees), so that they share the one draw call.
FACADE_BANDS = ("office", "residential", "industrial", "plain")
TILE_BAYS = 4
TILE_STOREYS = 4
BAND_V = 1.0 / len(FACADE_BANDS)


def band_v0(style: str) -> float:
    """Lowest v of a style's band (image row 0 is the top: the first band is at the top, v near 1)."""
    return 1.0 - (FACADE_BANDS.index(style) + 1) * BAND_V


WHITE_UV = (0.5, band_v0("plain") + 0.5 * BAND_V)


_QUAD = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)


@dataclass
class Batch:
    positions: np.ndarray  # (N, 3) float32
    normals: np.ndarray  # (N, 3) float32 unit
    albedo: np.ndarray  # (N, 3) float32 sRGB in [0, 1]
    uv: np.ndarray  # (N, 2) float32
    ao: np.ndarray  # (N,) float32 in [0, 1]
    indices: np.ndarray  # (F, 3) uint32 triangles, counter-clockwise seen from outside

    @property
    def n_triangles(self) -> int:
        return len(self.indices)

    def lit_colours(
        self, sun_dir: np.ndarray, sun: float, sky: float, tint_sun: np.ndarray, tint_sky: np.ndarray
    ) -> np.ndarray:
        """(N, 3) float32 vertex colours: albedo * (sky light from the upper hemisphere + Lambert sun)."""
        s = np.asarray(sun_dir, dtype=np.float32)
        lam = np.clip(self.normals @ s, 0.0, None)[:, None]
        # a wall sees half the sky plus light bounced off the ground, a roof all of the sky
        hemi = (0.68 + 0.32 * self.normals[:, 2])[:, None]
        light = sky * hemi * tint_sky[None, :] * self.ao[:, None] + sun * lam * tint_sun[None, :] * (
            0.35 + 0.65 * self.ao[:, None]
        )
        return np.clip(self.albedo * light, 0.0, 1.0).astype(np.float32)


class _Builder:
    def __init__(self) -> None:
        self.pos: list[np.ndarray] = []
        self.nrm: list[np.ndarray] = []
        self.alb: list[np.ndarray] = []
        self.uv: list[np.ndarray] = []
        self.ao: list[np.ndarray] = []
        self.idx: list[np.ndarray] = []
        self.n = 0

    def add(self, pos, nrm, alb, uv=None, ao=None, idx=None) -> None:
        """Vertices (n, 3) and triangles `idx` (m, 3) into them (default: consecutive triples)."""
        n = len(pos)
        tri = np.arange(n).reshape(-1, 3) if idx is None else np.asarray(idx).reshape(-1, 3)
        self.idx.append((tri + self.n).astype(np.uint32))
        self.n += n
        self.pos.append(np.asarray(pos, dtype=np.float32))
        self.nrm.append(np.broadcast_to(np.asarray(nrm, dtype=np.float32), (n, 3)))
        self.alb.append(np.broadcast_to(np.asarray(alb, dtype=np.float32), (n, 3)))
        self.uv.append(np.broadcast_to(np.asarray(WHITE_UV if uv is None else uv, dtype=np.float32), (n, 2)))
        self.ao.append(
            np.ones(n, np.float32) if ao is None else np.broadcast_to(np.asarray(ao, np.float32), (n,))
        )

    def quad(self, a, b, c, d, nrm, alb, uv=None, ao=None) -> None:
        """Quad a-b-c-d counter-clockwise seen from outside, as two triangles."""
        self.add(np.array([a, b, c, d], dtype=np.float32), nrm, alb, uv, ao, idx=_QUAD)

    def build(self) -> Batch:
        if not self.pos:
            z3, z2 = np.zeros((0, 3), np.float32), np.zeros((0, 2), np.float32)
            return Batch(z3, z3.copy(), z3.copy(), z2, np.zeros(0, np.float32), np.zeros((0, 3), np.uint32))
        return Batch(
            np.concatenate(self.pos),
            np.concatenate(self.nrm),
            np.concatenate(self.alb),
            np.concatenate(self.uv),
            np.concatenate(self.ao),
            np.concatenate(self.idx),
        )


@dataclass
class SceneGeometry:
    batches: dict[str, Batch]
    ground_map: np.ndarray  # (S, S, 3) uint8 albedo map of the inner ground (batch "ground"), row 0 north
    ground_region: tuple[float, float, float, float]  # (x0, y0, x1, y1) that the map covers, m

    @property
    def n_triangles(self) -> int:
        return sum(b.n_triangles for b in self.batches.values())

    def to_trimesh(self, sun_dir: np.ndarray):
        """One merged trimesh with vertex colours lit by `sun_dir` (for export / inspection)."""
        import trimesh

        pos, col, faces, n = [], [], [], 0
        for b in self.batches.values():
            if b.n_triangles:
                pos.append(b.positions)
                col.append(
                    b.lit_colours(
                        sun_dir / np.linalg.norm(sun_dir),
                        0.75,
                        0.55,
                        np.ones(3, np.float32),
                        np.ones(3, np.float32),
                    )
                )
                faces.append(b.indices + n)
                n += len(b.positions)
        p = np.concatenate(pos)
        rgba = np.concatenate([np.concatenate(col) * 255, np.full((len(p), 1), 255.0)], axis=1).astype(
            np.uint8
        )
        return trimesh.Trimesh(p, np.concatenate(faces), vertex_colors=rgba, process=False)


def _jitter(rng: np.random.Generator, colour, amount: float) -> np.ndarray:
    c = np.asarray(colour, dtype=np.float32) / 255.0
    k = 1.0 + amount * rng.uniform(-1.0, 1.0)
    hue = 1.0 + 0.5 * amount * rng.uniform(-1.0, 1.0, 3)
    return np.clip(c * k * hue, 0.0, 1.0)


def _walls(b: _Builder, corners: list[tuple[float, float]], z0: float, z1: float, alb, mat, rng) -> None:
    """Vertical walls along a closed counter-clockwise polygon.

    Textured walls are cut at the atlas tile's height (TILE_STOREYS storeys) so that v never wraps out
    of the style's band; u repeats (TILE_BAYS bays per unit) along the wall.
    """
    n = len(corners)
    style = mat.facade
    if style == "plain":
        cuts = [z0, z1]
    else:
        tile_h = TILE_STOREYS * mat.storey_m
        k0, k1 = math.floor(z0 / tile_h), math.ceil(z1 / tile_h)
        cuts = sorted({z0, z1, *[k * tile_h for k in range(k0 + 1, k1) if z0 < k * tile_h < z1]})
    v_lo = band_v0(style)
    for k in range(n):
        (ax, ay), (bx, by) = corners[k], corners[(k + 1) % n]
        length = math.hypot(bx - ax, by - ay)
        if length <= 1e-6:
            continue
        nrm = ((by - ay) / length, -(bx - ax) / length, 0.0)  # outward for a CCW polygon
        u0 = float(rng.integers(0, TILE_BAYS)) / TILE_BAYS  # offset by whole bays: walls differ
        u1 = u0 + max(round(length / mat.bay_m), 1) / TILE_BAYS  # whole bays: no window cut at a corner
        w_alb = np.clip(alb * (1.0 + 0.04 * rng.uniform(-1, 1)), 0, 1)
        for za, zb in zip(cuts[:-1], cuts[1:], strict=True):
            if style == "plain":
                uv = None
            else:
                tile_h = TILE_STOREYS * mat.storey_m
                base = math.floor(za / tile_h + 1e-9) * tile_h
                va = v_lo + BAND_V * (za - base) / tile_h
                vb = v_lo + BAND_V * min((zb - base) / tile_h, 1.0)
                uv = [(u0, va), (u1, va), (u1, vb), (u0, vb)]
            b.quad((ax, ay, za), (bx, by, za), (bx, by, zb), (ax, ay, zb), nrm, w_alb, uv=uv)


def _box(batches: dict[str, _Builder], o, rng) -> None:
    mat, p = o.material, o.primitive
    alb = _jitter(rng, mat.colour, mat.jitter)
    roof = _jitter(rng, mat.roof_colour or mat.colour, mat.jitter * 1.5)
    corners = p.corners()  # CCW seen from above (a clockwise yaw keeps the orientation)
    _walls(batches["main"], corners, p.z0, p.z1, alb, mat, rng)
    c3 = [(x, y, p.z1) for x, y in corners]
    batches["main"].quad(c3[0], c3[1], c3[2], c3[3], (0, 0, 1), roof)


def _cylinder(batches: dict[str, _Builder], o, rng, n: int = 12) -> None:
    """Prism with `n` sides and radial (smooth) normals, a sooty band at the top and a cap."""
    s, mat = o.spec, o.material
    alb = _jitter(rng, mat.colour, mat.jitter)
    top = np.asarray(mat.roof_colour or mat.colour, np.float32) / 255.0
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ca, sa = np.cos(a), np.sin(a)
    z0, z1 = s.z0, s.z0 + s.height
    zb = z1 - min(4.0, 0.05 * s.height)
    ring = np.stack([s.x + s.radius * ca, s.y + s.radius * sa], axis=1)
    nr = np.stack([ca, sa, np.zeros(n)], axis=1)
    k = np.arange(n)
    kn = (k + 1) % n
    side = np.stack([np.stack([k, kn, n + kn], 1), np.stack([k, n + kn, n + k], 1)], 1).reshape(-1, 3)
    pl = batches["main"]
    for lo, hi, col in ((z0, zb, alb), (zb, z1, alb * 0.5)):
        pos = np.concatenate([np.c_[ring, np.full(n, lo)], np.c_[ring, np.full(n, hi)]])
        pl.add(
            pos,
            np.concatenate([nr, nr]),
            col,
            ao=np.r_[np.full(n, 0.8 if lo == z0 else 1.0), np.ones(n)],
            idx=side,
        )
    cap = np.c_[ring, np.full(n, z1)]
    pl.add(cap, (0, 0, 1), top, idx=np.stack([np.zeros(n - 2, int), np.arange(1, n - 1), np.arange(2, n)], 1))


def _unit_crown(sides: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3, 3) triangles and (F, 3) outward face normals of a unit bipyramid (2 * sides faces).

    Trees are many and small on screen, and llvmpipe pays per triangle: ten faces read as a crown."""
    a = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a), np.zeros(sides)], axis=1)
    top, bot = np.array([0, 0, 1.0]), np.array([0, 0, -1.0])
    tris = []
    for k in range(sides):
        p, q = ring[k], ring[(k + 1) % sides]
        tris.append([p, q, top])  # counter-clockwise seen from outside
        tris.append([q, p, bot])
    tris = np.asarray(tris, np.float32)
    fn = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    return tris, (fn / np.linalg.norm(fn, axis=1, keepdims=True)).astype(np.float32)


def _tree(batches: dict[str, _Builder], o, rng) -> None:
    """Three-sided trunk into a bipyramid crown (16 triangles: trees are many, pixels few)."""
    s = o.spec
    pl = batches["main"]
    b = (s.height - s.trunk_height) / 2
    zc = s.trunk_height + b
    a = np.linspace(0, 2 * np.pi, 4)[:3] + rng.uniform(0, 2 * np.pi)
    trunk = np.array([0.34, 0.28, 0.22], np.float32)
    for k in range(3):
        a0, a1 = a[k], a[(k + 1) % 3]
        pa = (s.x + s.trunk_radius * math.cos(a0), s.y + s.trunk_radius * math.sin(a0))
        pb = (s.x + s.trunk_radius * math.cos(a1), s.y + s.trunk_radius * math.sin(a1))
        m = (a0 + a1) / 2 if a1 > a0 else (a0 + a1 + 2 * np.pi) / 2
        pl.quad((*pa, 0.0), (*pb, 0.0), (*pb, zc), (*pa, zc), (math.cos(m), math.sin(m), 0), trunk)
    tris, fn = _unit_crown()
    # Rotate and squash each crown a little so that no two trees look the same.
    yaw = rng.uniform(0, 2 * np.pi)
    rz = np.array(
        [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]], np.float32
    )
    scale = np.array([s.crown_radius, s.crown_radius, b], np.float32) * (
        1 + 0.1 * rng.uniform(-1, 1, 3)
    ).astype(np.float32)
    pos = (tris @ rz.T) * scale + np.array([s.x, s.y, zc], np.float32)
    nrm = (fn @ rz.T) / scale
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    base = np.asarray(s.colour, np.float32) / 255.0
    face_alb = np.clip(
        base[None, :]
        * (1.0 + 0.22 * rng.uniform(-1, 1, (len(tris), 1)))
        * (1.0 + 0.08 * rng.uniform(-1, 1, (len(tris), 3))),
        0,
        1,
    ).astype(np.float32)
    # Foliage shadows itself: darker underneath (AO from the face's height in the crown).
    ao = np.clip(0.5 + 0.5 * (tris[:, :, 2].mean(axis=1) * 0.5 + 0.5), 0.3, 1.0).astype(np.float32)
    pl.add(pos.reshape(-1, 3), np.repeat(nrm, 3, axis=0), np.repeat(face_alb, 3, axis=0), ao=np.repeat(ao, 3))


def _mesh(batches: dict[str, _Builder], o, rng) -> None:
    m = o.mesh
    tris = np.asarray(m.triangles, np.float32)
    fn = np.asarray(m.face_normals, np.float32)
    alb = _jitter(rng, o.material.colour, o.material.jitter)
    batches["double"].add(tris.reshape(-1, 3), np.repeat(fn, 3, axis=0), alb)  # winding unknown: two-sided


def _noise2d(rng: np.random.Generator, shape: tuple[int, int], cells: tuple[int, ...]) -> np.ndarray:
    """Smooth value noise, zero mean and unit deviation, summing octaves of `cells` grid cells across."""
    import cv2

    h, w = shape
    out = np.zeros(shape, np.float32)
    amp = 1.0
    for c in cells:
        g = rng.random((c, c)).astype(np.float32)
        out += amp * cv2.resize(g, (w, h), interpolation=cv2.INTER_CUBIC)
        amp *= 0.55
    return ((out - out.mean()) / max(float(out.std()), 1e-6)).astype(np.float32)


GROUND_MAP = 1024  # texels across the inner ground map (~2 m on the campus)


def _ground_region(world) -> tuple[float, float, float, float]:
    """Square (x0, y0, x1, y1) of the textured inner ground: the obstacles plus a 400 m margin."""
    half = world.ground.size_m / 2
    if world.obstacles:
        bb = np.array([o.primitive.bbox_xy for o in world.obstacles])
        x0, y0, x1, y1 = bb[:, 0].min(), bb[:, 1].min(), bb[:, 2].max(), bb[:, 3].max()
    else:
        x0 = y0 = -200.0
        x1 = y1 = 200.0
    for r in world.ground.paved:
        x0, y0, x1, y1 = min(x0, r[0]), min(y0, r[1]), max(x1, r[2]), max(y1, r[3])
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    side = max(x1 - x0, y1 - y0) + 800.0
    side = min(side, 2 * half)
    cx = min(max(cx, -half + side / 2), half - side / 2)
    cy = min(max(cy, -half + side / 2), half - side / 2)
    return (cx - side / 2, cy - side / 2, cx + side / 2, cy + side / 2)


def _ground_map(world, region, rng) -> np.ndarray:
    """(GROUND_MAP, GROUND_MAP, 3) uint8 albedo map: grass/field patches, paved areas, fine grain.

    Row 0 is the north edge (image convention; the GPU flips it so that v = 1 is north)."""
    g = world.ground
    s = GROUND_MAP
    x0, y0, x1, y1 = region
    side = x1 - x0
    n_patch = max(int(side / g.patch_scale_m), 2)
    big = _noise2d(rng, (s, s), (n_patch, n_patch * 3))
    t = np.clip(big * 0.6 + 0.2, 0, 1)[..., None]
    ca, cb = np.asarray(g.colour, np.float32) / 255, np.asarray(g.colour_b, np.float32) / 255
    col = (ca * (1 - t) + cb * t).astype(np.float32)
    fine = _noise2d(rng, (s, s), (s // 8, s // 2))
    grain = 0.08 if g.texture == "grass" else 0.04 if g.texture == "pavement" else 0.0
    col *= (1.0 + grain * fine)[..., None]
    xs = x0 + (np.arange(s) + 0.5) * side / s
    ys_up = y0 + (np.arange(s) + 0.5) * side / s  # ascending; row i of the map is ys_up[s - 1 - i]
    pc = np.asarray(g.paved_colour, np.float32) / 255
    for r in g.paved:
        c0, c1 = np.searchsorted(xs, r[0]), np.searchsorted(xs, r[2], side="right")
        k0, k1 = np.searchsorted(ys_up, r[1]), np.searchsorted(ys_up, r[3], side="right")
        r0, r1 = s - k1, s - k0  # row 0 = north
        if c1 > c0 and r1 > r0:
            blk = (slice(r0, r1), slice(c0, c1))
            col[blk] = pc * ((1.0 + 0.05 * fine[blk]) * (1.0 + 0.04 * big[blk]))[..., None]
    # fade to the plain far-ground colour at the map's border, where the untextured ring takes over
    edge = np.minimum(np.minimum(np.arange(s), np.arange(s)[::-1]) / (0.08 * s), 1.0).astype(np.float32)
    w = np.minimum(edge[:, None], edge[None, :])[..., None]
    col = col * w + far_ground_colour(world)[None, None] * (1 - w)
    return (np.clip(col, 0, 1) * 255 + 0.5).astype(np.uint8)


def far_ground_colour(world) -> np.ndarray:
    g = world.ground
    return (0.6 * np.asarray(g.colour, np.float32) + 0.4 * np.asarray(g.colour_b, np.float32)) / 255.0


def _ground(batches: dict[str, _Builder], world, rng) -> np.ndarray:
    """Inner square with the albedo map (2 triangles) plus an untextured ring out to the ground's edge."""
    half = world.ground.size_m / 2
    x0, y0, x1, y1 = _ground_region(world)
    ground_map = _ground_map(world, (x0, y0, x1, y1), rng)
    batches["ground"].quad(
        (x0, y0, 0),
        (x1, y0, 0),
        (x1, y1, 0),
        (x0, y1, 0),
        (0, 0, 1),
        (1, 1, 1),
        uv=[(0, 0), (1, 0), (1, 1), (0, 1)],
    )
    far = far_ground_colour(world)
    pl = batches["main"]
    for a, b, c, d in (
        ((-half, -half), (half, -half), (half, y0), (-half, y0)),  # south strip
        ((-half, y1), (half, y1), (half, half), (-half, half)),  # north strip
        ((-half, y0), (x0, y0), (x0, y1), (-half, y1)),  # west
        ((x1, y0), (half, y0), (half, y1), (x1, y1)),  # east
    ):
        if (b[0] - a[0]) > 1e-6 and (d[1] - a[1]) > 1e-6:
            pl.quad((*a, 0), (*b, 0), (*c, 0), (*d, 0), (0, 0, 1), far)
    return ground_map


def build_geometry(world) -> SceneGeometry:
    """Triangle batches of the whole world (deterministic for the world's seed)."""
    rng = child_rng(world.seed, "world.appearance")
    batches = {k: _Builder() for k in BATCHES}
    ground_map = _ground(batches, world, child_rng(world.seed, "world.ground"))
    for o in world.obstacles:
        if o.kind == "box":
            _box(batches, o, rng)
        elif o.kind == "cylinder":
            _cylinder(batches, o, rng)
        elif o.kind == "tree":
            _tree(batches, o, rng)
        elif o.kind == "mesh":
            _mesh(batches, o, rng)
    return SceneGeometry({k: v.build() for k, v in batches.items()}, ground_map, _ground_region(world))


def render_mesh(world, sun_dir_enu=(0.5, -0.4, 0.75)):
    """The merged, vertex-coloured trimesh of the whole scene (lit by `sun_dir_enu`), e.g. for export."""
    return build_geometry(world).to_trimesh(np.asarray(sun_dir_enu, dtype=float))
