"""The shipped worlds load and have the properties the experiments rely on; generators are seeded."""

from pathlib import Path

import numpy as np
import pytest

from ssa_sim.world import World, load_world
from ssa_sim.world.generator import expand_city_blocks, expand_tree_group
from ssa_sim.world.schema import CityBlocksSpec, TreeGroupSpec, WorldSpec

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


@pytest.fixture(scope="module")
def campus() -> World:
    return load_world(WORLDS / "tudelft_campus.yaml")


@pytest.mark.parametrize("name", ["tudelft_campus", "city_blocks", "park", "open_field"])
def test_shipped_worlds_load(name: str):
    w = load_world(WORLDS / f"{name}.yaml")
    assert w.name == name
    assert w.max_obstacle_height_m < 250.0
    assert len({o.name for o in w.obstacles}) == len(w.obstacles)


def test_campus_landmarks(campus: World):
    chimneys = [o for o in campus.obstacles if o.name.startswith("chimney_")]
    assert len(chimneys) == 4
    for c in chimneys:
        assert c.kind == "cylinder" and 3.0 <= 2 * c.spec.radius <= 4.0
    assert min(c.top_m for c in chimneys) > 90
    # the chimneys are the tallest things on the campus, well above what is around them
    others = [o.top_m for o in campus.obstacles if not o.name.startswith("chimney_")]
    assert max(others) < min(c.top_m for c in chimneys) - 30
    arch = campus.obstacle("architecture_tower")
    assert 45 <= arch.top_m <= 55
    assert campus.obstacle("aerospace_main").spec.material == "aerospace_blue"
    low = [o for o in campus.obstacles if o.kind == "box" and 8 <= o.top_m <= 20]
    assert len(low) > 50
    assert len([o for o in campus.obstacles if o.kind == "tree"]) > 50
    bb = np.array([o.primitive.bbox_xy for o in campus.obstacles])
    assert bb[:, 2].max() - bb[:, 0].min() == pytest.approx(1500, rel=0.1)
    assert bb[:, 3].max() - bb[:, 1].min() == pytest.approx(1000, rel=0.15)


def test_campus_simple_path_endpoints_are_clear(campus: World):
    for x in (-650.0, 650.0):
        assert campus.top_height_m(x, 130.0, 40.0) == 0.0
    # the path passes over low buildings, the architecture tower and the chimneys
    tops = [campus.top_height_m(x, 130.0, 2.0) for x in np.arange(-650, 651, 2.0)]
    assert max(tops) == pytest.approx(110.0)  # the chimneys stand on the line y = 130
    assert 50.0 in tops
    assert sum(1 for t in tops if 8 <= t <= 20) > 50


def test_generator_is_seeded():
    spec = CityBlocksSpec(seed=3, blocks=(3, 3))
    a, ta = expand_city_blocks(spec)
    b, tb = expand_city_blocks(spec)
    assert a == b and ta == tb
    c, _ = expand_city_blocks(CityBlocksSpec(seed=4, blocks=(3, 3)))
    assert [x.height for x in a] != [x.height for x in c]
    for box in a:
        assert 8.0 <= box.height <= 80.0


def test_generator_exclusion_keeps_the_rest():
    base = CityBlocksSpec(seed=3, blocks=(3, 3))
    excl = CityBlocksSpec(seed=3, blocks=(3, 3), exclude=[(0, 0, 120, 120)])
    full = {b.name: b for b in expand_city_blocks(base)[0]}
    part = {b.name: b for b in expand_city_blocks(excl)[0]}
    assert 0 < len(part) < len(full)
    assert all(full[n] == b for n, b in part.items())  # excluding a region does not reshuffle the others


def test_tree_group_is_seeded_and_spaced():
    g = TreeGroupSpec(name="g", region=(0, 0, 100, 50), count=20, min_spacing_m=6)
    t1, t2 = expand_tree_group(g, 5), expand_tree_group(g, 5)
    assert t1 == t2 and len(t1) == 20
    xy = np.array([(t.x, t.y) for t in t1])
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    assert d[~np.eye(20, dtype=bool)].min() >= 6
    assert all(t.trunk_height < t.height for t in t1)
    assert expand_tree_group(g, 6) != t1


def test_world_from_spec_matches_yaml(tmp_path: Path):
    text = "name: s\nseed: 4\ntree_groups: [{name: g, region: [0, 0, 50, 50], count: 5}]\n"
    (tmp_path / "s.yaml").write_text(text)
    a = load_world(tmp_path / "s.yaml")
    b = World.from_spec(
        WorldSpec.model_validate(
            {"name": "s", "seed": 4, "tree_groups": [{"name": "g", "region": [0, 0, 50, 50], "count": 5}]}
        )
    )
    assert [o.spec for o in a.obstacles] == [o.spec for o in b.obstacles]
