"""Swept-sphere collision, point queries, top heights and footprints."""

import math
from pathlib import Path

import numpy as np
import pytest

from ssa_sim.world import World, load_world
from ssa_sim.world.schema import WorldSpec

R_BODY = 0.3


@pytest.fixture(scope="module")
def world() -> World:
    spec = WorldSpec.model_validate(
        {
            "name": "t",
            "boxes": [
                {"name": "block", "x": 0, "y": 100, "w": 40, "d": 20, "height": 15},
                {"name": "turned", "x": 200, "y": 0, "w": 40, "d": 4, "height": 10, "yaw_deg": 45},
                {"name": "on_podium", "x": -200, "y": 0, "w": 10, "d": 10, "height": 5, "z0": 20},
            ],
            "cylinders": [{"name": "chimney", "x": 100, "y": 0, "radius": 1.5, "height": 100}],
            "trees": [
                {
                    "name": "oak",
                    "x": 0,
                    "y": -100,
                    "height": 12,
                    "trunk_height": 4,
                    "crown_radius": 4,
                    "trunk_radius": 0.4,
                }
            ],
        }
    )
    return World.from_spec(spec)


def test_chimney_crossed_between_two_steps_at_30_mps(world: World):
    """At 30 m/s with a coarse 1/5 s step (6 m) both ends are clear of the 3 m chimney: still a hit."""
    p0, p1 = np.array([97.0, 0.5, 50.0]), np.array([103.0, 0.5, 50.0])
    assert world.collide_point(p0, R_BODY) is None and world.collide_point(p1, R_BODY) is None
    hit = world.collide_segment(p0, p1, R_BODY)
    assert hit is not None and hit.obstacle == "chimney"
    # first contact where the sphere touches the circle: x = 100 - sqrt((1.5 + r)^2 - 0.5^2)
    x_contact = 100 - math.sqrt((1.5 + R_BODY) ** 2 - 0.5**2)
    assert hit.point[0] == pytest.approx(x_contact, abs=1e-9)
    assert hit.fraction == pytest.approx((x_contact - 97.0) / 6.0, abs=1e-12)


def test_chimney_at_physics_rate_no_tunnelling(world: World):
    """Step through the chimney at 30 m/s, 120 Hz: some step reports the hit, and it is the first contact."""
    dt, v = 1 / 120, 30.0
    p = np.array([95.0, 0.0, 60.0])
    first = None
    for _ in range(200):
        q = p + np.array([v * dt, 0, 0])
        hit = world.collide_segment(p, q, R_BODY)
        if hit is not None:
            first = hit
            break
        p = q
    assert first is not None and first.obstacle == "chimney"
    assert first.point[0] == pytest.approx(100 - 1.5 - R_BODY, abs=1e-9)


def test_passing_beside_and_above_the_chimney_misses(world: World):
    beside = world.collide_segment([90, 1.5 + R_BODY + 0.01, 50], [110, 1.5 + R_BODY + 0.01, 50], R_BODY)
    assert beside is None
    above = world.collide_segment([90, 0, 100 + R_BODY + 0.01], [110, 0, 100 + R_BODY + 0.01], R_BODY)
    assert above is None
    grazing_top = world.collide_segment([90, 0, 100 + R_BODY - 0.01], [110, 0, 100 + R_BODY - 0.01], R_BODY)
    assert grazing_top is not None and grazing_top.obstacle == "chimney"


def test_ground_contact(world: World):
    hit = world.collide_segment([500, 500, 1.0], [500, 500, -1.0], R_BODY)
    assert hit is not None and hit.obstacle == "ground"
    assert hit.fraction == pytest.approx((1.0 - R_BODY) / 2.0)
    assert hit.point[2] == pytest.approx(R_BODY)
    assert world.collide_point([500, 500, 0.1], R_BODY).obstacle == "ground"
    assert world.collide_segment([500, 500, 1.0], [500, 500, -1.0], R_BODY, ground=False) is None


def test_earliest_contact_wins(world: World):
    """A dive towards the ground through the block: the block (earlier) is reported, not the ground."""
    hit = world.collide_segment([0, 100, 30], [0, 100, -5], R_BODY)
    assert hit.obstacle == "block"
    assert hit.point[2] == pytest.approx(15 + R_BODY)


def test_box_yaw_is_clockwise(world: World):
    """'turned' (40 x 4 m, yaw 45 deg clockwise) runs from north-west to south-east through (200, 0)."""
    d = 15 / math.sqrt(2)
    assert world.collide_point([200 + d, -d, 5], 0.1).obstacle == "turned"
    assert world.collide_point([200 - d, d, 5], 0.1).obstacle == "turned"
    assert world.collide_point([200 + d, d, 5], 0.1) is None
    assert (
        world.collide_point([200 + 15, 0, 5], 0.1) is None
    )  # inside the unrotated box, outside the real one


def test_raised_box_can_be_passed_under(world: World):
    assert world.collide_segment([-210, 0, 10], [-190, 0, 10], R_BODY) is None
    assert world.collide_segment([-210, 0, 22], [-190, 0, 22], R_BODY).obstacle == "on_podium"


def test_tree_crown_and_trunk(world: World):
    assert world.collide_point([0, -100, 8], R_BODY).obstacle == "oak"  # crown centre
    assert world.collide_point([3.0, -100, 8], R_BODY).obstacle == "oak"  # inside the crown
    assert world.collide_point([0, -100, 1], R_BODY).obstacle == "oak"  # trunk
    assert world.collide_point([2.0, -100, 1.0], R_BODY) is None  # under the crown, beside the trunk
    assert world.collide_point([0, -100, 12 + R_BODY + 0.05], R_BODY) is None


def test_top_height(world: World):
    assert world.top_height_m(100, 0, 0.0) == 100.0
    assert world.top_height_m(100, 5, 2.0) == 0.0
    assert world.top_height_m(100, 5, 4.0) == 100.0
    assert world.top_height_m(0, 100, 1.0) == 15.0
    assert world.top_height_m(-200, 0, 1.0) == 25.0
    assert world.top_height_m(0, -100, 1.0) == 12.0
    assert world.top_height_m(600, 600, 50.0) == 0.0
    assert world.max_obstacle_height_m == 100.0


def test_footprints(world: World):
    fps = {name: (poly, top) for name, poly, top in world.footprints()}
    assert set(fps) == {"block", "turned", "on_podium", "chimney", "oak"}
    poly, top = fps["block"]
    assert poly.shape == (4, 2) and top == 15.0
    assert np.allclose(sorted(poly[:, 0]), [-20, -20, 20, 20]) and np.allclose(
        sorted(poly[:, 1]), [90, 90, 110, 110]
    )
    chim, _ = fps["chimney"]
    assert np.allclose(np.hypot(chim[:, 0] - 100, chim[:, 1]), 1.5)


def test_mesh_obstacle(tmp_path: Path):
    import trimesh

    trimesh.creation.box((10, 4, 30)).apply_translation((0, 0, 15)).export(tmp_path / "tower.stl")
    (tmp_path / "w.yaml").write_text(
        "name: m\nmeshes: [{name: tower, file: tower.stl, x: 50, y: 0, yaw_deg: 90, scale: 2}]\n"
    )
    w = load_world(tmp_path / "w.yaml")
    o = w.obstacle("tower")
    assert o.kind == "mesh" and o.top_m == pytest.approx(60.0)
    # yawed 90 deg: the 20 m long side now runs north-south
    assert w.collide_point([50, 9, 30], 0.1).obstacle == "tower"
    assert w.collide_point([59, 0, 30], 0.1) is None
    assert w.top_height_m(50, 0) == pytest.approx(60.0)


def test_campus_segment_along_the_simple_path():
    w = load_world(Path(__file__).resolve().parents[2] / "worlds" / "tudelft_campus.yaml")
    # at 30 m the path meets the architecture tower first (low buildings are below 20 m)
    hit = w.collide_segment([-650, 130, 30], [650, 130, 30], R_BODY)
    assert hit.obstacle == "architecture_tower"
    # at 80 m only the chimneys, the first of them first
    assert w.collide_segment([-650, 130, 80], [650, 130, 80], R_BODY).obstacle == "chimney_1"
    assert w.collide_segment([650, 130, 108], [-650, 130, 108], R_BODY).obstacle == "chimney_4"
    assert w.collide_segment([-650, 130, 120], [650, 130, 120], R_BODY) is None
