"""The world YAML format: pydantic models, parsed once at the boundary (see ssa_sim.config).

Units: metres, angles in degrees in the file (fields named `*_deg`), colours as 0-255 sRGB triplets.
Footprint yaw is compass-like: `yaw_deg` rotates the footprint clockwise seen from above, like a
heading (0 = the box's `d` side points north).

A world file has a `name`, an optional `seed` (for generated content and per-building colour jitter),
a `ground`, optional `materials` (added to / overriding the built-in ones of ssa_sim.world.materials),
and lists of `boxes`, `cylinders`, `trees`, `tree_groups`, `meshes` and `generators`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, field_validator, model_validator

from ssa_sim.config import StrictModel

# Physical ranges (docs/exit_status.md): anything outside them is a typo, not a world.
MAX_COORD_M = 100_000.0  # positions: within 100 km of the origin (the ground is at most 50 km wide)
MAX_SIZE_M = 10_000.0  # a footprint side, a radius, a spacing
MAX_HEIGHT_M = 2_000.0  # a structure's height or base height (the tallest building is 828 m)
MAX_TREE_M = 200.0  # the tallest trees are ~115 m

PosFloat = Annotated[float, Field(gt=0.0)]
Coord = Annotated[float, Field(ge=-MAX_COORD_M, le=MAX_COORD_M)]
Size = Annotated[float, Field(gt=0.0, le=MAX_SIZE_M)]
NonNegSize = Annotated[float, Field(ge=0.0, le=MAX_SIZE_M)]
Height = Annotated[float, Field(gt=0.0, le=MAX_HEIGHT_M)]
BaseHeight = Annotated[float, Field(ge=0.0, le=MAX_HEIGHT_M)]
TreeHeight = Annotated[float, Field(gt=0.0, le=MAX_TREE_M)]
Angle = Annotated[float, Field(ge=-720.0, le=720.0)]  # degrees, two turns either way
Seed = Annotated[int, Field(ge=0, le=2**63 - 1)]  # numpy SeedSequence needs a non-negative entropy
Rect = tuple[Coord, Coord, Coord, Coord]
Name = Annotated[str, Field(min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.\-]+$")]
Colour = tuple[
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
]
FacadeStyle = Literal["office", "residential", "industrial", "plain"]


class MaterialSpec(StrictModel):
    """Surface appearance: wall colour, roof colour and facade pattern."""

    colour: Colour
    roof_colour: Colour | None = None
    facade: FacadeStyle = "plain"
    storey_m: Annotated[float, Field(gt=0.0, le=100.0)] = 3.4  # window pattern repeats every storey
    bay_m: Annotated[float, Field(gt=0.0, le=100.0)] = 3.6  # ... and every bay horizontally
    jitter: Annotated[float, Field(ge=0.0, le=0.5)] = 0.06  # per-object brightness/colour jitter


class GroundSpec(StrictModel):
    size_m: Annotated[float, Field(ge=100.0, le=50000.0)] = 12000.0  # square, centred on the origin
    cell_m: Annotated[float, Field(ge=5.0, le=1000.0)] = 100.0  # vertex-colour grid spacing
    colour: Colour = (88, 108, 62)
    colour_b: Colour = (120, 118, 84)  # second colour of the large-scale patches (fields, dry grass)
    paved_colour: Colour = (128, 126, 120)
    paved: list[Rect] = []  # paved rectangles (xmin, ymin, xmax, ymax)
    patch_scale_m: Annotated[float, Field(gt=0.0, le=100_000.0)] = 400.0
    texture: Literal["grass", "pavement", "none"] = "grass"
    texture_tile_m: Size = 24.0

    @field_validator("paved")
    @classmethod
    def _rects(cls, v: list[tuple[float, float, float, float]]) -> list[tuple[float, float, float, float]]:
        for r in v:
            if not (r[0] < r[2] and r[1] < r[3]):
                raise ValueError(f"paved rectangle {r} must have xmin < xmax and ymin < ymax")
        return v


class BoxSpec(StrictModel):
    """A building: footprint centre (x, y), width w (local x) and depth d (local y), height above z0."""

    name: Name
    x: Coord
    y: Coord
    w: Size
    d: Size
    height: Height
    yaw_deg: Angle = 0.0
    z0: BaseHeight = 0.0
    material: Name = "concrete"


class CylinderSpec(StrictModel):
    """A vertical cylinder (chimney, silo, mast)."""

    name: Name
    x: Coord
    y: Coord
    radius: Annotated[float, Field(gt=0.0, le=1000.0)]
    height: Height
    z0: BaseHeight = 0.0
    material: Name = "chimney"


class TreeSpec(StrictModel):
    """A tree: trunk cylinder up to trunk_height, ellipsoidal crown from trunk_height to height."""

    name: Name
    x: Coord
    y: Coord
    height: TreeHeight
    trunk_height: TreeHeight
    crown_radius: Annotated[float, Field(gt=0.0, le=100.0)]
    trunk_radius: Annotated[float, Field(gt=0.0, le=20.0)] = 0.3
    colour: Colour = (58, 84, 40)

    @model_validator(mode="after")
    def _trunk_below_top(self) -> TreeSpec:
        if self.trunk_height >= self.height:
            raise ValueError(
                f"trunk_height ({self.trunk_height}) must be below the tree height ({self.height})"
            )
        if self.trunk_radius >= self.crown_radius:
            raise ValueError("trunk_radius must be smaller than crown_radius")
        return self


class TreeGroupSpec(StrictModel):
    """Seeded scatter of `count` trees in a rectangle (xmin, ymin, xmax, ymax); names are `<name>_<i>`."""

    name: Name
    region: Rect
    count: Annotated[int, Field(ge=1, le=5000)]
    height_m: tuple[TreeHeight, TreeHeight] = (8.0, 16.0)  # uniform range
    crown_fraction: tuple[PosFloat, PosFloat] = (0.55, 0.75)  # crown depth / height
    crown_radius_m: tuple[
        Annotated[float, Field(gt=0.0, le=100.0)], Annotated[float, Field(gt=0.0, le=100.0)]
    ] = (2.5, 5.0)
    min_spacing_m: Annotated[float, Field(ge=0.0, le=1000.0)] = 4.0
    colour: Colour = (58, 84, 40)

    @model_validator(mode="after")
    def _ranges(self) -> TreeGroupSpec:
        r = self.region
        if not (r[0] < r[2] and r[1] < r[3]):
            raise ValueError(f"region {r} must have xmin < xmax and ymin < ymax")
        for key in ("height_m", "crown_fraction", "crown_radius_m"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ValueError(f"{key} must be (low, high) with low <= high")
        if self.crown_fraction[1] >= 1.0:
            raise ValueError("crown_fraction must stay below 1 (the trunk needs some height)")
        return self


class MeshSpec(StrictModel):
    """A mesh file (OBJ/GLB/STL/PLY, path relative to the YAML), placed with a pose and a uniform scale.

    The mesh's own z = 0 is put at `z`; collisions use the mesh's oriented bounding box (conservative).
    """

    name: Name
    file: str = Field(min_length=1, max_length=4096)
    x: Coord = 0.0
    y: Coord = 0.0
    z: Annotated[float, Field(ge=-MAX_HEIGHT_M, le=MAX_HEIGHT_M)] = 0.0
    yaw_deg: Angle = 0.0
    scale: Annotated[float, Field(gt=0.0, le=10_000.0)] = 1.0
    material: Name = "concrete"


class CityBlocksSpec(StrictModel):
    """Procedural grid city: `blocks` x `blocks` blocks, each split into lots with one building each."""

    kind: Literal["city_blocks"] = "city_blocks"
    name: Name = "city"
    seed: Seed = 0
    origin: tuple[Coord, Coord] = (0.0, 0.0)  # south-west corner
    blocks: tuple[Annotated[int, Field(ge=1, le=60)], Annotated[int, Field(ge=1, le=60)]] = (6, 6)
    block_m: Annotated[float, Field(ge=10.0, le=1000.0)] = 90.0
    street_m: Annotated[float, Field(ge=4.0, le=1000.0)] = 20.0
    lots_per_side: tuple[Annotated[int, Field(ge=1, le=8)], Annotated[int, Field(ge=1, le=8)]] = (2, 4)
    setback_m: Annotated[float, Field(ge=0.0, le=500.0)] = 3.0
    height_m: tuple[Height, Height] = (8.0, 30.0)  # log-uniform range
    tall_fraction: Annotated[float, Field(ge=0.0, le=1.0)] = 0.05
    tall_height_m: tuple[Height, Height] = (40.0, 80.0)
    empty_fraction: Annotated[float, Field(ge=0.0, le=1.0)] = 0.1
    materials: list[Name] = ["brick", "concrete", "office_grey", "residential_light"]
    exclude: list[Rect] = []  # rectangles kept free of buildings
    street_trees: Annotated[float, Field(ge=0.0, le=1.0)] = (
        0.0  # probability of a tree at each lot's street front
    )

    @model_validator(mode="after")
    def _ranges(self) -> CityBlocksSpec:
        for key in ("height_m", "tall_height_m", "lots_per_side"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ValueError(f"{key} must be (low, high) with low <= high")
        if not self.materials:
            raise ValueError("materials must name at least one material")
        if 2 * self.setback_m >= self.block_m:
            raise ValueError("setback_m leaves no room for buildings in a block")
        return self


class ObstacleCourseSpec(StrictModel):
    """Seeded course along the x axis from (0, 0) to (length_m, 0), for flying worlds never seen before:
    buildings, towers and chimneys on and beside the line, and gantries (two posts and a thin horizontal
    beam across the line) whose beam top lies within `beam_band_m` of `flight_height_m`, i.e. level with
    the camera. One gantry stands `gantry_from_end_m` from each end, where a vehicle at a star's height meets it."""

    kind: Literal["obstacle_course"]
    name: Name = "course"
    seed: Seed = 0
    length_m: Annotated[float, Field(ge=200.0, le=20_000.0)] = 600.0
    flight_height_m: Annotated[float, Field(ge=2.0, le=500.0)] = 10.0
    beam_band_m: tuple[Annotated[float, Field(ge=-5.0, le=5.0)], Annotated[float, Field(ge=-5.0, le=5.0)]] = (
        -0.4,
        0.6,
    )
    beam_thickness_m: tuple[Size, Size] = (0.3, 0.6)
    gantry_from_end_m: Annotated[float, Field(ge=40.0, le=1000.0)] = 80.0
    obstacles: Annotated[int, Field(ge=0, le=500)] = 8  # in the middle stretch, besides the two gantries
    clear_m: Annotated[float, Field(ge=20.0, le=1000.0)] = 40.0  # nothing within this of either end

    @model_validator(mode="after")
    def _ranges(self) -> ObstacleCourseSpec:
        for key in ("beam_band_m", "beam_thickness_m"):
            lo, hi = getattr(self, key)
            if lo > hi:
                raise ValueError(f"{key} must be (low, high) with low <= high")
        if self.gantry_from_end_m < self.clear_m or 2 * self.gantry_from_end_m + 40.0 > self.length_m:
            raise ValueError("gantry_from_end_m must lie between clear_m and the middle of the course")
        return self


def _generator_kind(v: object) -> str:
    return v.get("kind", "city_blocks") if isinstance(v, dict) else getattr(v, "kind", "city_blocks")


# `kind` may be left out for a city (worlds written before the course existed).
Generator = Annotated[
    Annotated[CityBlocksSpec, Tag("city_blocks")] | Annotated[ObstacleCourseSpec, Tag("obstacle_course")],
    Discriminator(_generator_kind),
]


class WorldSpec(StrictModel):
    name: Name
    seed: Seed = 0
    description: str = Field("", max_length=10_000)
    ground: GroundSpec = GroundSpec()
    materials: dict[Name, MaterialSpec] = {}
    boxes: list[BoxSpec] = []
    cylinders: list[CylinderSpec] = []
    trees: list[TreeSpec] = []
    tree_groups: list[TreeGroupSpec] = []
    meshes: list[MeshSpec] = []
    generators: list[Generator] = []
