import math

import numpy as np
import pytest

from ssa_sim import frames


def test_level_north_body_axes_in_enu():
    r = frames.rot_enu_from_body(0.0, 0.0, 0.0)
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)  # forward = north
    np.testing.assert_allclose(r @ [0, 1, 0], [1, 0, 0], atol=1e-12)  # right = east
    np.testing.assert_allclose(r @ [0, 0, 1], [0, 0, -1], atol=1e-12)  # down = -up


def test_yaw_east_pitch_up_roll_right():
    r = frames.rot_enu_from_body(0.0, 0.0, math.pi / 2)
    np.testing.assert_allclose(r @ [1, 0, 0], [1, 0, 0], atol=1e-12)
    r = frames.rot_enu_from_body(0.0, math.radians(30), 0.0)
    fwd = r @ [1, 0, 0]
    assert fwd[2] == pytest.approx(0.5)  # nose up
    r = frames.rot_enu_from_body(math.radians(30), 0.0, 0.0)
    right = r @ [0, 1, 0]
    assert right[2] == pytest.approx(-0.5)  # right wing down


@pytest.mark.parametrize("rpy", [(0.1, -0.2, 0.3), (-1.0, 0.5, -2.5), (0.0, 1.2, 3.0)])
def test_euler_round_trip(rpy):
    r = frames.rot_enu_from_body(*rpy)
    np.testing.assert_allclose(frames.euler_from_rot_enu(r), rpy, atol=1e-12)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)


def test_camera_looks_forward_and_tilts_up():
    r_wc, pos = frames.camera_pose_enu(np.zeros(3), 0.0, 0.0, 0.0, offset_body=[0.2, 0, 0])
    np.testing.assert_allclose(r_wc[:, 2], [0, 1, 0], atol=1e-12)  # optical axis north
    np.testing.assert_allclose(r_wc[:, 1], [0, 0, -1], atol=1e-12)  # image down = world down
    np.testing.assert_allclose(pos, [0, 0.2, 0], atol=1e-12)
    r_wc, _ = frames.camera_pose_enu(np.zeros(3), 0.0, 0.0, 0.0, tilt=math.radians(10))
    assert r_wc[2, 2] == pytest.approx(math.sin(math.radians(10)))


def test_units_and_wrap():
    assert frames.FT_TO_M * frames.M_TO_FT == pytest.approx(1.0)
    assert frames.wrap_pi(3 * math.pi) == pytest.approx(-math.pi)
    assert frames.heading_of(np.array([1.0, 0, 0])) == pytest.approx(math.pi / 2)
