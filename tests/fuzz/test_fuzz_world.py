"""Fuzz the world YAML boundary (load_world): a small world with one of everything, mutated."""

from __future__ import annotations

from pathlib import Path

import pytest
from fuzz_helpers import check_boundary, dump_yaml, examples, mutated, raw_texts
from hypothesis import given, settings
from hypothesis import strategies as st

from ssa_sim.world import load_world

BASE_WORLD = {
    "name": "fuzz_world",
    "seed": 3,
    "description": "one of everything",
    "ground": {
        "size_m": 2000,
        "cell_m": 100,
        "colour": [88, 108, 62],
        "paved": [[-50, -50, 50, 50]],
        "texture": "grass",
        "texture_tile_m": 24,
    },
    "materials": {
        "red_brick": {
            "colour": [150, 60, 40],
            "roof_colour": [60, 60, 60],
            "facade": "office",
            "storey_m": 3.2,
            "bay_m": 3.0,
            "jitter": 0.05,
        }
    },
    "boxes": [
        {
            "name": "hall",
            "x": 100,
            "y": 20,
            "w": 30,
            "d": 20,
            "height": 15,
            "yaw_deg": 10,
            "material": "red_brick",
        },
        {"name": "beam", "x": 200, "y": 0, "w": 2, "d": 40, "height": 0.5, "z0": 9.5},
    ],
    "cylinders": [{"name": "chimney", "x": 150, "y": -30, "radius": 1.5, "height": 40}],
    "trees": [{"name": "oak", "x": -40, "y": 60, "height": 12, "trunk_height": 4, "crown_radius": 4}],
    "tree_groups": [{"name": "park", "region": [-300, -300, -200, -200], "count": 5, "height_m": [8, 14]}],
    "generators": [
        {
            "kind": "city_blocks",
            "name": "city",
            "seed": 1,
            "origin": [300, 300],
            "blocks": [2, 2],
            "block_m": 60,
            "street_m": 15,
            "lots_per_side": [1, 2],
        },
        {"kind": "obstacle_course", "name": "course", "seed": 2, "length_m": 300, "obstacles": 3},
    ],
}


@pytest.fixture
def workdir(tmp_path: Path) -> Path:
    return tmp_path


def _load(workdir: Path, text: str) -> str:
    f = workdir / "world.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return check_boundary("world", lambda: load_world(f), f, workdir=workdir)


def test_base_world_loads(tmp_path):
    assert _load(tmp_path, dump_yaml(BASE_WORLD)) == "ok"


@settings(max_examples=examples(400))
@given(doc=mutated(BASE_WORLD))
def test_mutated_world(tmp_path_factory, doc):
    _load(tmp_path_factory.mktemp("w"), dump_yaml(doc))


@settings(max_examples=examples(60))
@given(text=raw_texts())
def test_broken_world_file(tmp_path_factory, text):
    _load(tmp_path_factory.mktemp("w"), text)


@settings(max_examples=examples(60))
@given(
    name=st.sampled_from(["missing.obj", "bad.obj", "flat.obj", "x.txt", "../outside.stl", "empty.ply"]),
    body=st.sampled_from(["", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "garbage\x00\x01", "v 1 2\nf 1 1 1\n"]),
    scale=st.sampled_from([1.0, 0.0, -1.0, 1e300, float("nan")]),
)
def test_world_with_mesh_files(tmp_path_factory, name, body, scale):
    d = tmp_path_factory.mktemp("w")
    if name != "missing.obj":
        (d / Path(name).name).write_text(body, encoding="utf-8")
    doc = {"name": "mesh_world", "meshes": [{"name": "m", "file": name, "scale": scale}]}
    (d / "world.yaml").write_text(dump_yaml(doc), encoding="utf-8")
    f = d / "world.yaml"
    check_boundary("world", lambda: load_world(f), f, workdir=d)
