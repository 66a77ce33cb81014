"""Malformed or inconsistent world files raise ConfigError naming the file and the field."""

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.world import load_world

GOOD_BOX = "{name: b1, x: 0, y: 0, w: 10, d: 10, height: 12}"

CASES = [
    # (id, yaml text, expected field in the message, expected words in the message)
    ("bad_yaml", "name: w\nboxes: [ {name: b1, x: 0\n", "line", "invalid YAML"),
    ("not_a_mapping", "- just\n- a list\n", None, "expected a mapping"),
    ("unknown_top_key", "name: w\nbuildings: []\n", "buildings", "unknown key"),
    (
        "unknown_box_key",
        "name: w\nboxes: [{name: b1, x: 0, y: 0, w: 10, d: 10, height: 12, colour: red}]\n",
        "boxes[0].colour",
        "unknown key",
    ),
    (
        "negative_height",
        "name: w\nboxes: [{name: b1, x: 0, y: 0, w: 10, d: 10, height: -3}]\n",
        "boxes[0].height",
        "greater than 0",
    ),
    (
        "wrong_type",
        "name: w\nboxes: [{name: b1, x: east, y: 0, w: 10, d: 10, height: 3}]\n",
        "boxes[0].x",
        "number",
    ),
    (
        "zero_radius",
        "name: w\ncylinders: [{name: c1, x: 0, y: 0, radius: 0, height: 50}]\n",
        "cylinders[0].radius",
        "greater than 0",
    ),
    (
        "empty_name",
        "name: w\nboxes: [{name: '', x: 0, y: 0, w: 10, d: 10, height: 3}]\n",
        "boxes[0].name",
        "at least 1",
    ),
    ("missing_name", "boxes: []\n", "name", "required key is missing"),
    (
        "duplicate_names",
        f"name: w\nboxes: [{GOOD_BOX}, {GOOD_BOX}]\n",
        "boxes[1].name",
        "duplicate obstacle name",
    ),
    (
        "duplicate_across_kinds",
        f"name: w\nboxes: [{GOOD_BOX}]\ncylinders: [{{name: b1, x: 50, y: 0, radius: 2, height: 9}}]\n",
        "cylinders[0].name",
        "duplicate",
    ),
    (
        "reserved_ground_name",
        "name: w\nboxes: [{name: ground, x: 0, y: 0, w: 10, d: 10, height: 3}]\n",
        "boxes[0].name",
        "duplicate",
    ),
    (
        "trunk_taller_than_tree",
        "name: w\ntrees: [{name: t1, x: 0, y: 0, height: 8, trunk_height: 9, crown_radius: 3}]\n",
        "trees[0]",
        "trunk_height",
    ),
    (
        "unknown_material",
        "name: w\nboxes: [{name: b1, x: 0, y: 0, w: 10, d: 10, height: 3, material: cheese}]\n",
        "boxes[0].material",
        "unknown material",
    ),
    (
        "missing_mesh_file",
        "name: w\nmeshes: [{name: m1, file: nowhere/tower.obj}]\n",
        "meshes[0].file",
        "mesh file not found",
    ),
    (
        "bad_mesh_suffix",
        "name: w\nmeshes: [{name: m1, file: world.yaml}]\n",
        "meshes[0].file",
        "unsupported mesh format",
    ),
    (
        "outside_ground",
        "name: w\nground: {size_m: 1000}\nboxes: [{name: b1, x: 800, y: 0, w: 10, d: 10, height: 3}]\n",
        "ground.size_m",
        "outside the ground",
    ),
    (
        "bad_region",
        "name: w\ntree_groups: [{name: g, region: [10, 0, 0, 10], count: 3}]\n",
        "tree_groups[0]",
        "xmin < xmax",
    ),
    (
        "bad_colour",
        "name: w\nground: {colour: [300, 0, 0]}\n",
        "ground.colour[0]",
        "less than or equal to 255",
    ),
    (
        "generator_unknown_material",
        "name: w\ngenerators: [{kind: city_blocks, materials: [cheese]}]\n",
        "generators[0].materials",
        "unknown material",
    ),
    ("generator_bad_kind", "name: w\ngenerators: [{kind: village}]\n", "generators[0].kind", "city_blocks"),
    ("bad_name_chars", "name: 'my world'\n", "name", "pattern"),
]


@pytest.mark.parametrize("case_id,text,field,words", CASES, ids=[c[0] for c in CASES])
def test_bad_world_raises_config_error(
    tmp_path: Path, case_id: str, text: str, field: str | None, words: str
):
    path = tmp_path / "world.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_world(path)
    msg = str(exc.value)
    assert str(path) in msg, msg
    if field is not None:
        assert field in msg, msg
    assert words in msg, msg
    assert "\n" not in msg


def test_missing_world_file(tmp_path: Path):
    with pytest.raises(ConfigError, match="file not found"):
        load_world(tmp_path / "absent.yaml")


def test_cli_bad_world_is_one_line_exit_2(tmp_path: Path):
    path = tmp_path / "world.yaml"
    path.write_text("name: w\nboxes: [{name: b1, x: 0, y: 0, w: 10, d: 10, height: -1}]\n")
    out = tmp_path / "frame.png"
    res = subprocess.run(
        [sys.executable, "-m", "ssa_sim", "view", str(path), "--pose", "0,0,10,0,0,0", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 2
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert "Traceback" not in res.stderr
    assert "boxes[0].height" in lines[0] and str(path) in lines[0]
    assert not out.exists()


def test_cli_bad_pose_is_one_line_exit_2(tmp_path: Path):
    world = Path(__file__).resolve().parents[2] / "worlds" / "open_field.yaml"
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "ssa_sim",
            "view",
            str(world),
            "--pose",
            "0,0,10,0,0",
            "--out",
            str(tmp_path / "f.png"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 2
    assert "--pose" in res.stderr and "Traceback" not in res.stderr
    assert len([ln for ln in res.stderr.splitlines() if ln.strip()]) == 1


def test_valid_minimal_world_loads(tmp_path: Path):
    path = tmp_path / "w.yaml"
    path.write_text(
        textwrap.dedent(f"""\
        name: tiny
        boxes: [{GOOD_BOX}]
        """)
    )
    w = load_world(path)
    assert w.name == "tiny" and [o.name for o in w.obstacles] == ["b1"]
