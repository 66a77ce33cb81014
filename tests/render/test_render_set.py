"""render-set (poses, sky draws, the mask folder), the new sky presets, and the commands' bad input."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim import cli
from ssa_sim.errors import InputError
from ssa_sim.render import sky as skymod
from ssa_sim.render import sky_presets
from ssa_sim.render.camera import CameraModel
from ssa_sim.tools.render_set import sample_poses
from ssa_sim.world import load_world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
FIRST_FOUR = ("clear", "scattered", "overcast", "low_sun")


def main(argv: list[str]) -> int:
    """cli.main with every command module loaded (independent of the lazy command tables)."""
    orig = cli.build_parser
    try:
        cli.build_parser = lambda a=None, full=False: orig(a, full=True)
        return cli.main(argv)
    finally:
        cli.build_parser = orig


def test_poses_flyable_and_in_range():
    world = load_world(WORLDS / "tudelft_campus.yaml")
    poses = sample_poses(world, 200, seed=4)
    assert poses == sample_poses(world, 200, seed=4)
    for p in poses:
        x, y, z = p.position_enu
        assert 5.0 <= z <= 200.0
        assert abs(p.roll) <= math.radians(45) and abs(p.pitch) <= math.radians(20) and abs(p.yaw) <= math.pi
        assert world.collide_point((x, y, z), 3.0) is None
    assert max(abs(p.roll) for p in poses) > math.radians(40)


def test_resolve_sky():
    assert sky_presets.resolve_sky("dusk", 3) == "dusk"
    draws = [sky_presets.resolve_sky("random", s) for s in range(300)]
    assert draws == [sky_presets.resolve_sky("random", s) for s in range(300)]
    assert set(draws) == set(sky_presets.PRESETS)  # every preset can occur
    with pytest.raises(InputError):
        sky_presets.resolve_sky("purple", 0)


def _composite(name: str, z: float, pitch: float = -0.2, depth_value: float = 800.0):
    from ssa_sim.frames import camera_pose_enu

    cam = CameraModel()
    m = skymod.SkyModel(sky_presets.PRESETS[name], 0, cam)
    rgb = np.full((120, 160, 3), 40, np.uint8)
    depth = np.full((120, 160), depth_value, np.float32)
    depth[:20] = 0.0
    r, pos = camera_pose_enu(
        np.array([0.0, 0.0, z]), 0.0, pitch, math.radians(90), np.array([0.15, 0, 0]), 0.0
    )
    return m.composite(rgb, depth, r, pos)


def test_new_presets_keep_old_fields_default():
    # the first four presets do not use any of the new effects, so they composite as before
    for name in FIRST_FOUR:
        p = sky_presets.PRESETS[name]
        assert (p.haze_scale_height_m, p.glare, p.veil, p.cloud_fade_start, p.cloud_fade_width) == (
            0.0,
            0.0,
            0.0,
            0.02,
            0.1,
        )
        assert (p.texture, p.texture_cloud) == (0.0, 0.0)  # no fine sky texture: the first look


def _sky_detail(rgb: np.ndarray, sky: np.ndarray) -> float:
    """Mean |Laplacian| of the grey image over the sky (away from the horizon): pixel-scale structure."""
    y = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY).astype(np.float32)
    inner = cv2.erode(sky.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    return float(np.abs(cv2.Laplacian(y, cv2.CV_32F))[inner].mean())


@pytest.mark.parametrize("name", ["grey_overcast", "low_clouds"])
def test_fine_sky_texture(name):
    # the texture adds pixel-scale structure to the sky only, seeded; the mask does not change
    base = sky_presets.PRESETS[name]
    assert base.texture > 0.0 and base.texture_cloud > 0.0
    flat = sky_presets.with_overrides(base, texture=0.0, texture_cloud=0.0)
    cam = CameraModel()
    from ssa_sim.frames import camera_pose_enu

    rgb = np.full((120, 160, 3), 60, np.uint8)
    depth = np.full((120, 160), 300.0, np.float32)
    depth[:70] = 0.0  # sky above row 70
    r, pos = camera_pose_enu(np.array([0.0, 0.0, 50.0]), 0.0, math.radians(15), 0.3, np.zeros(3), 0.0)
    with_tex, mask = skymod.SkyModel(base, 0, cam).composite(rgb, depth, r, pos)
    again, _ = skymod.SkyModel(base, 0, cam).composite(rgb, depth, r, pos)
    without, mask0 = skymod.SkyModel(flat, 0, cam).composite(rgb, depth, r, pos)
    assert np.array_equal(with_tex, again)
    assert np.array_equal(mask, mask0)
    assert np.array_equal(with_tex[~mask], without[~mask])  # geometry untouched
    assert not np.array_equal(with_tex[mask], without[mask])
    if name == "grey_overcast":  # a flat deck: the texture is most of its pixel-scale structure
        assert _sky_detail(with_tex, mask) > 1.1 * _sky_detail(without, mask)


def test_fog_and_layered_haze():
    clear, _ = _composite("clear", 50.0)
    fog, _ = _composite("fog_1km", 50.0)
    assert fog[60:].mean() > clear[60:].mean() + 60  # 800 m of 1 km fog: the dark ground is mostly gone
    low, _ = _composite("fog_3km", 10.0)
    high, _ = _composite("fog_3km", 200.0)
    assert low[60:].mean() > high[60:].mean() + 3  # the same range from higher up: thinner air, less haze


def test_glare_brightens_geometry_towards_the_sun():
    # sun_glare's sun is at azimuth 90 deg (east), elevation 14: the camera looks east, pitched up 10 deg
    with_glare, _ = _composite("sun_glare", 50.0, pitch=math.radians(10), depth_value=300.0)
    p = sky_presets.with_overrides(sky_presets.PRESETS["sun_glare"], glare=0.0, veil=0.0)
    cam = CameraModel()
    from ssa_sim.frames import camera_pose_enu

    m = skymod.SkyModel(p, 0, cam)
    rgb = np.full((120, 160, 3), 40, np.uint8)
    depth = np.full((120, 160), 300.0, np.float32)
    depth[:20] = 0.0
    r, pos = camera_pose_enu(
        np.array([0.0, 0.0, 50.0]), 0.0, math.radians(10), math.radians(90), np.array([0.15, 0, 0]), 0.0
    )
    without, _ = m.composite(rgb, depth, r, pos)
    assert with_glare[30:].astype(int).mean() > without[30:].astype(int).mean() + 5


def _digest(folder: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(folder.rglob("*")):
        if f.is_file():
            h.update(f.relative_to(folder).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()


def test_render_set_writes_mask_folder_deterministically(tmp_path: Path):
    args = [
        "render-set",
        str(WORLDS / "tudelft_campus.yaml"),
        "--frames",
        "6",
        "--camera",
        "uav_cmos",
        "--sky",
        "random",
        "--seed",
        "2",
    ]
    assert main(args + ["--out", str(tmp_path / "a")]) == 0
    assert main(args + ["--out", str(tmp_path / "b")]) == 0
    a = tmp_path / "a"
    assert _digest(a) == _digest(tmp_path / "b")
    names = sorted(p.stem for p in (a / "images").glob("*.png"))
    assert names == sorted(p.stem for p in (a / "masks").glob("*.png")) and len(names) == 6
    m = cv2.imread(str(a / "masks" / f"{names[0]}.png"), cv2.IMREAD_GRAYSCALE)
    assert m.shape == (120, 160) and set(np.unique(m)) <= {0, 255}
    assert (a / "poses.csv").read_text().count("\n") == 7
    # eval-seg reads it as it reads photographs
    assert (
        cli.main(
            [
                "eval-seg",
                "--data",
                str(a),
                "--out",
                str(tmp_path / "ev"),
                "--no-curves",
                "--methods",
                "otsu_blue",
            ]
        )
        == 0
    )


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--camera", "gopro"], "error: --camera: preset: unknown camera preset 'gopro'"),
        (["--sky", "purple"], "error: --sky: unknown sky preset 'purple'"),
        (["--frames", "0"], "error: --frames: must be in 1..100000"),
    ],
)
def test_render_set_bad_input_one_line(tmp_path: Path, capsys, argv, needle):
    out = tmp_path / "out"
    base = ["render-set", str(WORLDS / "open_field.yaml"), "--frames", "2", "--out", str(out)]
    assert main(base + argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(needle) and "\n" not in err and "Traceback" not in err
    assert not out.exists()


def test_compare_sets_prints_metric(tmp_path: Path, capsys):
    from tests.render.test_realism import write_set

    a, b = write_set(tmp_path / "a", 3, 0), write_set(tmp_path / "b", 3, 1)
    assert main(["compare-sets", str(a), str(b)]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("feature_distance ") and float(last.split()[1]) > 0
    assert main(["compare-sets", str(a), str(tmp_path / "missing")]) == 2


def test_bench_camera_prints_metric(capsys):
    assert main(["bench", "camera", "--frames", "20", "--repeats", "1"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("camera_ms ") and float(last.split()[1]) > 0
    assert main(["bench", "camera", "--camera", "nope"]) == 2
