"""Onboard camera geometry: sky fraction, horizon row and roll, determinism (one GL context per process)."""

import math
from pathlib import Path

import numpy as np
import pytest

from ssa_sim.frames import camera_pose_enu
from ssa_sim.render.camera import CameraModel
from ssa_sim.render.renderer import Renderer, get_renderer
from ssa_sim.world import World, load_world
from ssa_sim.world.schema import WorldSpec

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
CAM = CameraModel()


@pytest.fixture(scope="module")
def field() -> World:
    return load_world(WORLDS / "open_field.yaml")


@pytest.fixture(scope="module")
def campus() -> World:
    return load_world(WORLDS / "tudelft_campus.yaml")


@pytest.fixture(scope="module")
def wall_world() -> World:
    return World.from_spec(
        WorldSpec.model_validate(
            {"name": "wall", "boxes": [{"name": "wall", "x": 0, "y": 105, "w": 400, "d": 10, "height": 300}]}
        )
    )


def horizon_rows(mask: np.ndarray) -> np.ndarray:
    """Per column, the v coordinate of the sky/ground boundary (sky on top): sky count - 0.5."""
    return mask.sum(axis=0) - 0.5


def test_frame_types(field: World):
    f = get_renderer(field, CAM, "clear").render([0, 0, 10], 0, 0, 0)
    assert f.rgb.shape == (120, 160, 3) and f.rgb.dtype == np.uint8
    assert f.sky_mask.shape == (120, 160) and f.sky_mask.dtype == bool
    assert f.depth_m.dtype == np.float32
    assert np.all(np.isinf(f.depth_m[f.sky_mask])) and np.all(np.isfinite(f.depth_m[~f.sky_mask]))
    assert np.all(f.depth_m[~f.sky_mask] > 0)


@pytest.mark.parametrize("sky", ["clear", "scattered", "overcast", "low_sun"])
def test_camera_straight_up_sees_only_sky(campus: World, sky: str):
    # between the aerospace faculty and the path, 30 m up: pitched up 90 degrees
    f = get_renderer(campus, CAM, sky).render([-150, -20, 30], 0.0, math.radians(90), 0.0)
    assert f.sky_mask.all()


def test_wall_5m_ahead_fills_the_view(wall_world: World):
    # camera (not body) exactly 5 m in front of the wall face at y = 100, looking north
    r_wc, _ = camera_pose_enu(np.zeros(3), 0.0, 0.0, 0.0)
    f = get_renderer(wall_world, CAM, "scattered").render_cv_pose(r_wc, [0.0, 95.0, 20.0])
    assert not f.sky_mask.any()
    assert f.depth_m[60, 80] == pytest.approx(5.0, abs=0.01)
    # through the body pose, the mount offset (0.15 m forward) counts
    g = get_renderer(wall_world, CAM, "scattered").render([0.0, 95.0, 20.0], 0.0, 0.0, 0.0)
    assert g.depth_m[60, 80] == pytest.approx(5.0 - CAM.offset_body_m[0], abs=0.01)


@pytest.mark.parametrize("pitch_deg", [-15.0, 0.0, 10.0, 25.0])
def test_horizon_row_matches_pinhole_model(field: World, pitch_deg: float):
    f = get_renderer(field, CAM, "clear").render([0, 0, 2.0], 0.0, math.radians(pitch_deg), 0.0)
    # pitching up by theta moves the horizon down: v = cy + fy tan(theta)
    v_expected = CAM.cy + CAM.fy * math.tan(math.radians(pitch_deg))
    rows = horizon_rows(f.sky_mask)
    # the mask boundary lies between the last pixel centre above and the first below the horizon,
    # so it is within half a pixel (a half-pixel error in the principal point would show here)
    assert np.all(np.abs(rows - v_expected) <= 0.5 + 1e-6), (rows.min(), rows.max(), v_expected)
    # and the projection of a far point on the horizon agrees
    r_wc, pos = camera_pose_enu(
        np.array([0, 0, 2.0]), 0.0, math.radians(pitch_deg), 0.0, np.asarray(CAM.offset_body_m), CAM.tilt_rad
    )
    far = np.array([0.0, 1e6, pos[2]])
    uv = CAM.project((r_wc.T @ (far - pos))[None, :])[0]
    assert abs(uv[1] - v_expected) < 0.01


@pytest.mark.parametrize("roll_deg", [-30.0, -10.0, 15.0, 35.0])
def test_rolling_rotates_the_horizon_by_the_same_angle(field: World, roll_deg: float):
    f = get_renderer(field, CAM, "clear").render([0, 0, 50.0], math.radians(roll_deg), 0.0, 0.0)
    rows = horizon_rows(f.sky_mask)
    slope, _ = np.polyfit(np.arange(CAM.width), rows, 1)
    # right wing down (positive roll) turns the image of the horizon anticlockwise: dv/du = -tan(roll)
    assert math.degrees(math.atan(slope)) == pytest.approx(-roll_deg, abs=0.5)


def test_tilted_mount_moves_the_horizon(field: World):
    cam = CameraModel(tilt_rad=math.radians(10))
    f = get_renderer(field, cam, "clear").render([0, 0, 2.0], 0.0, 0.0, 0.0)
    assert np.all(np.abs(horizon_rows(f.sky_mask) - (cam.cy + cam.fy * math.tan(math.radians(10)))) <= 1.0)


def test_same_seed_same_bytes_other_seed_other_clouds(campus: World):
    pose = ([-600, 130, 20], 0.05, 0.1, math.radians(80))
    a = Renderer(campus, CAM, "scattered", seed=3).render(*pose)
    b = Renderer(campus, CAM, "scattered", seed=3).render(*pose)
    assert a.rgb.tobytes() == b.rgb.tobytes() and np.array_equal(a.sky_mask, b.sky_mask)
    c = Renderer(campus, CAM, "scattered", seed=4).render(*pose)
    assert np.array_equal(a.sky_mask, c.sky_mask)  # clouds are sky: the mask does not depend on them
    assert a.rgb.tobytes() != c.rgb.tobytes()


def test_presets_look_different_and_plausible(campus: World):
    pose = ([-620, 120, 15], 0.0, math.radians(5), math.radians(90))
    frames = {
        s: get_renderer(campus, CAM, s).render(*pose) for s in ["clear", "scattered", "overcast", "low_sun"]
    }
    masks = [f.sky_mask for f in frames.values()]
    assert all(np.array_equal(masks[0], m) for m in masks)
    assert 0.2 < masks[0].mean() < 0.9
    for name, f in frames.items():
        sky = f.rgb[f.sky_mask].astype(float)
        ground = f.rgb[~f.sky_mask].astype(float)
        assert sky.mean() > ground.mean(), name  # sky brighter than the ground, as in photographs
    clear_sky = frames["clear"].rgb[frames["clear"].sky_mask].astype(float).mean(axis=0)
    overcast_sky = frames["overcast"].rgb[frames["overcast"].sky_mask].astype(float).mean(axis=0)
    assert clear_sky[2] - clear_sky[0] > 40  # blue
    assert overcast_sky[2] - overcast_sky[0] < 15  # grey


def test_sky_brighter_and_less_saturated_towards_horizon(field: World):
    f = get_renderer(field, CAM, "clear").render([0, 0, 2.0], 0.0, math.radians(30), 0.0)
    top, low = (
        f.rgb[2].astype(float).mean(axis=0),
        f.rgb[int(horizon_rows(f.sky_mask).min()) - 2].astype(float).mean(axis=0),
    )
    assert low.sum() > top.sum()
    sat = lambda c: (c.max() - c.min()) / c.max()  # noqa: E731
    assert sat(low) < sat(top)


def test_unknown_preset(field: World):
    from ssa_sim.errors import InputError

    with pytest.raises(InputError, match="unknown sky preset"):
        get_renderer(field, CAM, "purple")


def test_renderer_cache_shares_file_worlds_and_is_bounded(field: World):
    from ssa_sim.render import renderer as rmod

    again = load_world(WORLDS / "open_field.yaml")
    assert get_renderer(field, CAM, "clear") is get_renderer(again, CAM, "clear")
    for s in ["clear", "scattered", "overcast", "low_sun", "clear"]:
        get_renderer(field, CAM, s, seed=99)
    assert len(rmod._CACHE) <= rmod._CACHE_SIZE


def test_mesh_file_is_rendered(tmp_path: Path):
    import trimesh

    trimesh.creation.box((20, 20, 60)).apply_translation((0, 0, 30)).export(tmp_path / "tower.obj")
    (tmp_path / "w.yaml").write_text("name: m\nmeshes: [{name: tower, file: tower.obj, x: 0, y: 100}]\n")
    w = load_world(tmp_path / "w.yaml")
    f = get_renderer(w, CAM, "clear").render([0, 0, 10], 0.0, 0.0, 0.0)
    # the tower (x -10..10 at 100 m, up to 60 m) covers the middle columns above the horizon
    assert not f.sky_mask[30, 80] and f.sky_mask[30, 10] and f.sky_mask[30, 150]
    assert f.depth_m[40, 80] == pytest.approx(90.0 - CAM.offset_body_m[0], abs=0.2)
