"""World: the obstacles of a scene, loaded from YAML, with collision and height queries.

    world = load_world("worlds/tudelft_campus.yaml")
    hit = world.collide_segment(p_prev, p_next, radius_m=0.3)   # Hit | None
    world.top_height_m(x, y, radius_m=5.0)                       # 0.0 over bare ground

World holds the obstacle list, the ground spec and the resolved materials; the render geometry built
from them lives on the render floor (ssa_sim.render.geometry).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ssa_sim.config import load_yaml, parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.world.collision import (
    CollisionGrid,
    Compound,
    Ellipsoid,
    Hit,
    OrientedBox,
    Primitive,
    VerticalCylinder,
    sweep_world,
)
from ssa_sim.world.generator import expand_city_blocks, expand_obstacle_course, expand_tree_group
from ssa_sim.world.materials import BUILTIN_MATERIALS
from ssa_sim.world.schema import (
    BoxSpec,
    CylinderSpec,
    GroundSpec,
    MaterialSpec,
    MeshSpec,
    TreeSpec,
    WorldSpec,
)

log = logging.getLogger(__name__)

MESH_SUFFIXES = (".obj", ".glb", ".gltf", ".stl", ".ply", ".off")


@dataclass(frozen=True)
class Obstacle:
    """One named obstacle. `kind` is box | cylinder | tree | mesh; `top_m` the height of its top (m)."""

    name: str
    kind: str
    top_m: float
    spec: BoxSpec | CylinderSpec | TreeSpec | MeshSpec
    primitive: Primitive = field(repr=False)
    material: MaterialSpec | None = field(default=None, repr=False)
    mesh: object | None = field(default=None, repr=False)  # trimesh.Trimesh in world coordinates (meshes)


class World:
    """Obstacles + ground of a scene. Build with `load_world(path)` or `World.from_spec(spec, source)`."""

    def __init__(
        self,
        spec: WorldSpec,
        obstacles: list[Obstacle],
        materials: dict[str, MaterialSpec],
        source: str = "<memory>",
    ):
        self.spec = spec
        self.name = spec.name
        self.seed = spec.seed
        self.source = source
        self.ground: GroundSpec = spec.ground
        self.obstacles = obstacles
        self.materials = materials
        self._by_name = {o.name: o for o in obstacles}
        self._grid = CollisionGrid([o.primitive for o in obstacles])

    # ---- construction ---------------------------------------------------------------------------
    @classmethod
    def from_spec(
        cls, spec: WorldSpec, source: str | Path = "<memory>", base_dir: Path | None = None
    ) -> World:
        return _build(spec, str(source), base_dir or Path("."))

    # ---- queries --------------------------------------------------------------------------------
    @property
    def max_obstacle_height_m(self) -> float:
        return max((o.top_m for o in self.obstacles), default=0.0)

    def obstacle(self, name: str) -> Obstacle:
        return self._by_name[name]

    def collide_segment(self, p0, p1, radius_m: float, ground: bool = True) -> Hit | None:
        """First contact of a sphere of radius `radius_m` swept from p0 to p1 (ENU, m), or None.

        Exact for the whole segment (no sampling), so nothing tunnels between two physics steps. The
        ground (z = 0) counts, as obstacle "ground", unless `ground=False`.
        """
        return sweep_world(self._grid, p0, p1, radius_m, ground)

    def collide_point(self, p, radius_m: float, ground: bool = True) -> Hit | None:
        """Does a sphere of radius `radius_m` at p (ENU) overlap anything? Hit.fraction is 0."""
        return sweep_world(self._grid, p, p, radius_m, ground)

    def top_height_m(self, x: float, y: float, radius_m: float = 0.0) -> float:
        """Highest top of the geometry whose footprint lies within `radius_m` of (x, y); 0 for bare ground."""
        r = float(radius_m)
        best = 0.0
        for p in self._grid.candidates(x - r, y - r, x + r, y + r, -math.inf):
            if p.top_m > best and p.footprint_distance(x, y) <= r:
                best = p.top_m
        return best

    def footprints(self) -> list[tuple[str, np.ndarray, float]]:
        """(name, (N, 2) polygon in ENU x/y, top_m) of every obstacle, for top-view plots."""
        out = []
        for o in self.obstacles:
            out.append((o.name, footprint_polygon(o), o.top_m))
        return out

    def __repr__(self) -> str:
        return (
            f"World({self.name!r}, {len(self.obstacles)} obstacles, max {self.max_obstacle_height_m:.1f} m)"
        )


def footprint_polygon(o: Obstacle, n: int = 24) -> np.ndarray:
    p = o.primitive
    if isinstance(p, OrientedBox):
        return np.asarray(p.corners())
    if isinstance(p, VerticalCylinder):
        cx, cy, r = p.cx, p.cy, p.radius
    elif isinstance(p, Compound):  # a tree: the crown outline
        e = next(q for q in p.parts if isinstance(q, Ellipsoid))
        cx, cy, r = e.cx, e.cy, e.a
    else:
        raise TypeError(f"no footprint for {type(p).__name__}")
    a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1)


def load_world(path: str | Path) -> World:
    """Read and validate a world YAML file; any problem raises ConfigError naming the file and field."""
    path = Path(path)
    spec = parse_model(WorldSpec, load_yaml(path), path)
    return _build(spec, str(path), path.parent)


# ---- building ------------------------------------------------------------------------------------
def _box_prim(s: BoxSpec) -> OrientedBox:
    return OrientedBox(
        s.name, "box", s.x, s.y, s.w / 2, s.d / 2, math.radians(s.yaw_deg), s.z0, s.z0 + s.height
    )


def _tree_prim(s: TreeSpec) -> Compound:
    b = (s.height - s.trunk_height) / 2
    return Compound(
        s.name,
        "tree",
        [
            VerticalCylinder(s.name, "tree", s.x, s.y, s.trunk_radius, 0.0, s.trunk_height + b),
            Ellipsoid(s.name, "tree", s.x, s.y, s.trunk_height + b, s.crown_radius, b),
        ],
    )


def _load_mesh(s: MeshSpec, where: str, source: str, base_dir: Path):
    import trimesh

    f = (base_dir / s.file).resolve()
    if not f.is_file():
        raise ConfigError(source, f"{where}.file", f"mesh file not found: {s.file}")
    if f.suffix.lower() not in MESH_SUFFIXES:
        raise ConfigError(
            source, f"{where}.file", f"unsupported mesh format {f.suffix!r} (use {', '.join(MESH_SUFFIXES)})"
        )
    try:
        mesh = trimesh.load(f, force="mesh")
    except Exception as exc:  # trimesh raises many kinds; all mean "not a usable mesh"
        raise ConfigError(source, f"{where}.file", f"cannot read mesh {s.file}: {exc}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ConfigError(source, f"{where}.file", f"mesh {s.file} has no triangles")
    mesh = mesh.copy()
    yaw = math.radians(s.yaw_deg)
    # Clockwise yaw seen from above = rotation by -yaw about +z.
    tf = trimesh.transformations.rotation_matrix(-yaw, [0, 0, 1])
    tf[:3, :3] *= s.scale
    tf[:3, 3] = (s.x, s.y, s.z)
    mesh.apply_transform(tf)
    # Collision proxy: the yaw-aligned bounding box of the placed mesh.
    local = (mesh.vertices[:, :2] - (s.x, s.y)) @ np.array(
        [[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]]
    )
    lo, hi = local.min(axis=0), local.max(axis=0)
    c = (lo + hi) / 2
    cx = s.x + c[0] * math.cos(yaw) + c[1] * math.sin(yaw)
    cy = s.y - c[0] * math.sin(yaw) + c[1] * math.cos(yaw)
    z0, z1 = float(mesh.vertices[:, 2].min()), float(mesh.vertices[:, 2].max())
    if z1 <= z0 or np.any(hi - lo <= 0):
        raise ConfigError(source, f"{where}.file", f"mesh {s.file} is flat (zero extent)")
    prim = OrientedBox(s.name, "mesh", cx, cy, (hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, yaw, z0, z1)
    return mesh, prim


def _build(spec: WorldSpec, source: str, base_dir: Path) -> World:
    materials = dict(BUILTIN_MATERIALS)
    materials.update(spec.materials)
    obstacles: list[Obstacle] = []
    seen: dict[str, str] = {"ground": "(reserved for the ground)"}

    def add(o: Obstacle, where: str) -> None:
        if o.name in seen:
            raise ConfigError(
                source, f"{where}.name", f"duplicate obstacle name {o.name!r} (also {seen[o.name]})"
            )
        seen[o.name] = where
        obstacles.append(o)

    def material(name: str, where: str) -> MaterialSpec:
        if name not in materials:
            raise ConfigError(
                source,
                f"{where}.material",
                f"unknown material {name!r} (known: {', '.join(sorted(materials))})",
            )
        return materials[name]

    def add_box(s: BoxSpec, where: str) -> None:
        add(Obstacle(s.name, "box", s.z0 + s.height, s, _box_prim(s), material(s.material, where)), where)

    def add_tree(s: TreeSpec, where: str) -> None:
        add(Obstacle(s.name, "tree", s.height, s, _tree_prim(s)), where)

    for i, s in enumerate(spec.boxes):
        add_box(s, f"boxes[{i}]")

    def add_cylinder(s: CylinderSpec, where: str) -> None:
        prim = VerticalCylinder(s.name, "cylinder", s.x, s.y, s.radius, s.z0, s.z0 + s.height)
        add(Obstacle(s.name, "cylinder", s.z0 + s.height, s, prim, material(s.material, where)), where)

    for i, s in enumerate(spec.cylinders):
        add_cylinder(s, f"cylinders[{i}]")
    for i, s in enumerate(spec.trees):
        add_tree(s, f"trees[{i}]")
    for i, g in enumerate(spec.tree_groups):
        for t in expand_tree_group(g, spec.seed):
            add_tree(t, f"tree_groups[{i}]")
    for i, s in enumerate(spec.meshes):
        where = f"meshes[{i}]"
        mesh, prim = _load_mesh(s, where, source, base_dir)
        add(Obstacle(s.name, "mesh", prim.top_m, s, prim, material(s.material, where), mesh), where)
    for i, g in enumerate(spec.generators):
        where = f"generators[{i}]"
        if g.kind == "obstacle_course":
            boxes, cylinders = expand_obstacle_course(g)
            for s in boxes:
                add_box(s, where)
            for c in cylinders:
                add_cylinder(c, where)
            continue
        for m in g.materials:
            if m not in materials:
                raise ConfigError(source, f"{where}.materials", f"unknown material {m!r}")
        boxes, trees = expand_city_blocks(g)
        for s in boxes:
            add_box(s, where)
        for t in trees:
            add_tree(t, where)
    half = spec.ground.size_m / 2
    for o in obstacles:
        x0, y0, x1, y1 = o.primitive.bbox_xy
        if x0 < -half or y0 < -half or x1 > half or y1 > half:
            raise ConfigError(
                source,
                "ground.size_m",
                f"obstacle {o.name!r} lies outside the ground ({spec.ground.size_m} m square)",
            )
    log.debug("world %s: %d obstacles from %s", spec.name, len(obstacles), source)
    return World(spec, obstacles, materials, source)
