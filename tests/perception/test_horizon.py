import math

import numpy as np
import pytest

from ssa_sim.frames import camera_pose_enu
from ssa_sim.perception.horizon import clip_segment, project_horizon, up_in_camera
from ssa_sim.render.camera import CameraModel

CAM = CameraModel()


def test_level_flight_horizon_through_image_centre():
    h = project_horizon(CAM, 0.0, 0.0)
    np.testing.assert_allclose(h.foot_px, [CAM.cx, CAM.cy], atol=1e-9)
    np.testing.assert_allclose(h.tangent_px, [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(h.normal_px, [0.0, -1.0], atol=1e-12)  # sky side is up in the image
    assert h.v_at(0.0) == pytest.approx(CAM.cy) and h.v_at(159.0) == pytest.approx(CAM.cy)
    assert h.signed_distance_px(80.0, 0.0) == pytest.approx(CAM.cy)  # top row is above
    assert h.signed_distance_px(80.0, 119.0) == pytest.approx(CAM.cy - 119.0)
    assert h.angle_rad == pytest.approx(0.0)


@pytest.mark.parametrize("pitch_deg", [-20.0, -5.0, 3.0, 10.0, 30.0])
def test_pitch_up_moves_horizon_down_by_fx_tan_theta(pitch_deg):
    th = math.radians(pitch_deg)
    h = project_horizon(CAM, 0.0, th)
    for u in (0.0, CAM.cx, 159.0):  # the line stays horizontal
        assert h.v_at(u) == pytest.approx(CAM.cy + CAM.fx * math.tan(th), abs=1e-9)
    np.testing.assert_allclose(h.foot_px, [CAM.cx, CAM.cy + CAM.fx * math.tan(th)], atol=1e-9)


@pytest.mark.parametrize("roll_deg", [-40.0, -10.0, 5.0, 25.0, 60.0])
def test_roll_rotates_horizon_by_phi(roll_deg):
    phi = math.radians(roll_deg)
    h = project_horizon(CAM, phi, 0.0)
    assert h.angle_rad == pytest.approx(phi, abs=1e-12)
    np.testing.assert_allclose(h.foot_px, [CAM.cx, CAM.cy], atol=1e-9)  # rotation about the optical axis
    # right wing down (phi > 0): the horizon rises (smaller v) towards the right of the image
    slope = h.v_at(CAM.cx + 10.0) - h.v_at(CAM.cx)
    assert slope == pytest.approx(-10.0 * math.tan(phi), abs=1e-9)


def test_camera_tilt_moves_horizon_down():
    tilt = math.radians(15.0)
    cam = CameraModel(tilt_rad=tilt)
    h = project_horizon(cam, 0.0, 0.0)
    assert h.v_at(cam.cx) == pytest.approx(cam.cy + cam.fy * math.tan(tilt))
    h2 = project_horizon(cam, 0.0, math.radians(-15.0))  # pitching down by the tilt levels the camera
    assert h2.v_at(cam.cx) == pytest.approx(cam.cy, abs=1e-9)


@pytest.mark.parametrize(
    "roll,pitch,yaw,tilt",
    [(0.3, -0.2, 1.0, 0.0), (-0.5, 0.25, -2.0, 0.2), (0.1, 0.05, 3.0, 0.35), (0.6, -0.4, 0.5, -0.1)],
)
def test_world_horizontal_directions_project_onto_the_line(roll, pitch, yaw, tilt):
    """Independent check through frames.camera_pose_enu and CameraModel.project, including yaw."""
    cam = CameraModel(tilt_rad=tilt)
    h = project_horizon(cam, roll, pitch)
    r_wc, _ = camera_pose_enu(np.zeros(3), roll, pitch, yaw, tilt=tilt)
    fwd = r_wc[:, 2]
    base = math.atan2(fwd[0], fwd[1])  # azimuth of the optical axis
    hits = 0
    for daz in np.radians(np.arange(-40, 41, 10)):
        az = base + daz
        for el, sign in ((0.0, 0), (math.radians(4.0), 1), (math.radians(-4.0), -1)):
            d_world = np.array([math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)])
            d_cam = r_wc.T @ d_world
            if d_cam[2] <= 0.1:
                continue
            u, v = cam.project(d_cam[None, :])[0]
            dist = h.signed_distance_px(u, v)
            if sign == 0:
                assert dist == pytest.approx(0.0, abs=1e-6)
                hits += 1
            else:
                assert np.sign(dist) == sign
    assert hits >= 3
    # n . ray > 0 is the same test as the image-plane half space
    n = up_in_camera(cam, roll, pitch)
    np.testing.assert_allclose(n, r_wc.T @ [0.0, 0.0, 1.0], atol=1e-12)


def test_yaw_does_not_matter():
    a = camera_pose_enu(np.zeros(3), 0.2, 0.1, 0.0)[0].T @ [0, 0, 1]
    b = camera_pose_enu(np.zeros(3), 0.2, 0.1, 2.5)[0].T @ [0, 0, 1]
    np.testing.assert_allclose(a, b, atol=1e-12)
    np.testing.assert_allclose(up_in_camera(CAM, 0.2, 0.1), a, atol=1e-12)


def test_horizon_at_infinity_when_looking_straight_up_or_down():
    up = project_horizon(CAM, 0.0, math.pi / 2)
    assert up.at_infinity and up.sky_everywhere and up.endpoints_in_image() is None
    down = project_horizon(CAM, 0.0, -math.pi / 2)
    assert down.at_infinity and not down.sky_everywhere


def test_endpoints_and_clipping():
    ends = project_horizon(CAM, 0.0, 0.0).endpoints_in_image()
    xs = sorted(p[0] for p in ends)
    assert xs == pytest.approx([-0.5, 159.5]) and all(p[1] == pytest.approx(CAM.cy) for p in ends)
    # pitched down 60 deg: the horizon is above the image top
    assert project_horizon(CAM, 0.0, math.radians(-60)).endpoints_in_image() is None
    assert clip_segment(np.array([-10.0, -10.0]), np.array([-5.0, 50.0]), 160, 120) is None
