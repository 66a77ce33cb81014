import math

import numpy as np
import pytest

from ssa_sim.errors import InputError
from ssa_sim.frames import camera_pose_enu
from ssa_sim.perception.bins import HorizonBinner, paper_bin_step_x_px
from ssa_sim.render.camera import CameraModel

CAM = CameraModel()
H, W = CAM.height, CAM.width


def world_az_el(cam, roll, pitch):
    """(H, W) azimuth relative to the heading and elevation of every pixel ray, via frames (independent
    of the binner's own formulas)."""
    r_wc, _ = camera_pose_enu(np.zeros(3), roll, pitch, 0.0, tilt=cam.tilt_rad)
    uu, vv = np.meshgrid(np.arange(cam.width, dtype=float), np.arange(cam.height, dtype=float))
    rays = np.stack([(uu - cam.cx) / cam.fx, (vv - cam.cy) / cam.fy, np.ones_like(uu)], axis=-1)
    d = rays @ r_wc.T
    az = np.arctan2(d[..., 0], d[..., 1])  # yaw 0 = north: azimuth from north, clockwise
    el = np.arctan2(d[..., 2], np.hypot(d[..., 0], d[..., 1]))
    return az, el


def obstacle_mask(cam, roll, pitch, az_lo, az_hi, el_top, el_bottom=-1.0):
    """Sky mask (True = sky) of an obstacle covering azimuths [az_lo, az_hi] up to elevation el_top."""
    az, el = world_az_el(cam, roll, pitch)
    obstacle = (az >= az_lo) & (az <= az_hi) & (el <= el_top) & (el >= el_bottom)
    return ~obstacle


def test_bin_width_16px_at_zero_roll_and_column_membership():
    b = HorizonBinner(CAM, 10, "earth")
    hz = b.horizon(0.0, 0.0)
    assert b.bin_width_px == 16.0 and b.bin_step_x_px(hz) == 16.0
    for u, expect in ((0, 0), (15, 0), (16, 1), (79, 4), (80, 5), (143, 8), (144, 9), (159, 9)):
        sky = np.ones((H, W), bool)
        sky[:, u] = False
        m = b.measure(sky, None, 0.0, 0.0)
        assert m.counts[expect] == 60 and m.s_all == 60, (u, m.counts)  # 60 rows above the horizon


def test_roll_dependent_step_reproduces_fig7():
    assert paper_bin_step_x_px(160, 10, 0.0) == 16.0
    roll = math.acos(13.8 / 16.0)  # the reading of Fig. 7: dx = 16 cos(phi)
    assert math.degrees(roll) == pytest.approx(30.4, abs=0.05)
    assert paper_bin_step_x_px(160, 10, roll) == pytest.approx(13.8, abs=1e-9)
    b = HorizonBinner(CAM, 10, "earth")
    hz = b.horizon(roll, 0.0)
    assert b.bin_step_x_px(hz) == pytest.approx(13.8, abs=1e-9)
    # the borders meet the horizon 16 px apart along it, 13.8 px apart along x
    borders = b.bin_borders(hz)
    starts = np.array([seg[0] for seg in borders if abs(hz.signed_distance_px(*seg[0])) < 1e-6])
    assert len(starts) >= 8
    steps = np.diff(starts, axis=0)
    np.testing.assert_allclose(np.hypot(steps[:, 0], steps[:, 1]), 16.0, atol=1e-9)
    np.testing.assert_allclose(np.abs(steps[:, 0]), 13.8, atol=1e-9)


@pytest.mark.parametrize("roll_deg,pitch_deg", [(0.0, 0.0), (20.0, 8.0), (-35.0, -6.0)])
def test_centre_bin_at_intersection_with_orthogonal_through_image_centre(roll_deg, pitch_deg):
    roll, pitch = math.radians(roll_deg), math.radians(pitch_deg)
    b10 = HorizonBinner(CAM, 10, "earth")
    hz = b10.horizon(roll, pitch)
    foot = hz.foot_px
    assert hz.signed_distance_px(*foot) == pytest.approx(0.0, abs=1e-9)  # on the horizon
    to_centre = np.array([CAM.cx, CAM.cy]) - foot
    assert abs(float(to_centre @ hz.tangent_px)) < 1e-9  # along the orthogonal through the centre
    # 10 bins: the foot is the border between bins 4 and 5; 11 bins: the middle of bin 5.
    b11 = HorizonBinner(CAM, 11, "earth")
    for shift, b, expect in ((-3.0, b10, 4), (3.0, b10, 5), (0.0, b11, 5), (-6.0, b11, 5), (6.0, b11, 5)):
        p = foot + shift * hz.tangent_px + 5.0 * hz.normal_px  # 5 px above the horizon
        sky = np.ones((H, W), bool)
        sky[int(round(p[1])), int(round(p[0]))] = False
        m = b.measure(sky, None, roll, pitch)
        assert m.s_all == 1 and m.counts[expect] == 1, (shift, m.counts)


def test_rectangle_protruding_above_horizon_body_and_earth_level():
    sky = np.ones((H, W), bool)
    sky[30:, 100:111] = False  # a building from the bottom up to row 30, columns 100..110
    for mode in ("body", "earth"):
        m = HorizonBinner(CAM, 10, mode).measure(sky, None, 0.0, 0.0)
        assert m.counts[6] == 11 * 30 and m.s_all == 11 * 30  # rows 30..59, in bin 6 (u 96..111)


def test_obstacle_below_horizon_is_not_counted():
    sky = np.ones((H, W), bool)
    sky[61:, :] = False
    for mode in ("body", "earth"):
        assert HorizonBinner(CAM, 10, mode).measure(sky, None, 0.0, 0.0).s_all == 0
    # pitching down 10 deg raises the horizon above row 61: now part of it is above
    assert HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, math.radians(-10)).s_all == 0
    m = HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, math.radians(10))
    assert m.s_all == 160 * (int(math.floor(CAM.cy + CAM.fx * math.tan(math.radians(10)))) - 60)


def test_rolled_obstacle_lands_in_its_earth_bin_but_spreads_over_body_bins():
    roll = math.radians(25.0)
    # bin 7 spans s in [32, 48) px along the horizon; at zero pitch s = fx tan(azimuth)
    az_lo, az_hi = math.atan(33.0 / CAM.fx), math.atan(46.0 / CAM.fx)
    sky = obstacle_mask(CAM, roll, 0.0, az_lo, az_hi, math.radians(15.0), math.radians(0.5))
    n_obstacle = int((~sky).sum())
    assert n_obstacle > 100
    earth = HorizonBinner(CAM, 10, "earth").measure(sky, None, roll, 0.0)
    assert earth.counts[7] == n_obstacle and earth.s_all == n_obstacle
    body = HorizonBinner(CAM, 10, "body").measure(sky, None, roll, 0.0)
    assert body.s_all == n_obstacle  # all above the horizon ...
    assert (
        body.counts[7] < n_obstacle and np.count_nonzero(body.counts) >= 2
    )  # ... but not in one column band
    # the same obstacle seen level lands in bin 7 with both layouts
    sky0 = obstacle_mask(CAM, 0.0, 0.0, az_lo, az_hi, math.radians(15.0), math.radians(0.5))
    for mode in ("earth", "body"):
        m = HorizonBinner(CAM, 10, mode).measure(sky0, None, 0.0, 0.0)
        assert m.counts[7] == m.s_all == int((~sky0).sum())


def test_body_mode_without_state_counts_the_top_half():
    sky = np.zeros((H, W), bool)  # everything obstacle
    b = HorizonBinner(CAM, 10, "body")
    m = b.measure(sky, None, 0.0, 0.0)
    np.testing.assert_array_equal(m.counts, np.full(10, 16 * 60))
    np.testing.assert_array_equal(b.capacity(), np.full(10, 16 * 60))
    # the earth bins at large roll leave the image corners out
    e = HorizonBinner(CAM, 10, "earth").measure(sky, None, math.radians(30), 0.0)
    assert 0 < e.s_all < W * H / 2


def test_uncertainty_sums_per_bin():
    rng = np.random.default_rng(0)
    unc = rng.uniform(0.0, 0.5, (H, W)).astype(np.float32)
    sky = np.ones((H, W), bool)
    sky[10:40, 20:50] = False
    sky[80:, :] = False  # below the horizon: neither counted nor its uncertainty
    m = HorizonBinner(CAM, 10, "body").measure(sky, unc, 0.0, 0.0)
    for k in range(10):
        cols = slice(16 * k, 16 * (k + 1))
        obs = ~sky[:60, cols]
        assert m.obstacle_uncertainty[k] == pytest.approx(
            float(unc[:60, cols][obs].astype(float).sum()), rel=1e-6
        )
    assert m.uncertainty_sum == pytest.approx(float(unc[:60].astype(float).sum()), rel=1e-6)
    # earth mode at zero attitude: the same sums
    e = HorizonBinner(CAM, 10, "earth").measure(sky, unc, 0.0, 0.0)
    np.testing.assert_allclose(e.obstacle_uncertainty, m.obstacle_uncertainty, rtol=1e-9)
    # pitched up 10 deg: rows 60..73 join the part above the horizon
    p = HorizonBinner(CAM, 10, "earth").measure(sky, unc, 0.0, math.radians(10))
    assert p.uncertainty_sum == pytest.approx(float(unc[:74].astype(float).sum()), rel=1e-6)
    none = HorizonBinner(CAM, 10, "body").measure(sky, None, 0.0, 0.0)
    assert none.uncertainty_sum == 0 and none.obstacle_uncertainty.sum() == 0


@pytest.mark.parametrize("pitch_deg", [0.0, 10.0, -5.0])
def test_theta_r_is_the_elevation_of_the_obstacle_top(pitch_deg):
    pitch = math.radians(pitch_deg)
    el_top = math.radians(12.0)
    sky = obstacle_mask(CAM, 0.0, pitch, -0.2, 0.1, el_top)
    m = HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, pitch)
    pixel_angle = 1.0 / CAM.fy
    assert m.theta_r_rad <= el_top + 1e-9
    assert m.theta_r_rad == pytest.approx(el_top, abs=pixel_angle)
    # the obstacle lies in the centre bins, but only partly: the centre top is no higher than the overall
    assert m.theta_r_centre_rad <= m.theta_r_rad + 1e-12
    side = obstacle_mask(CAM, 0.0, pitch, -0.8, -0.6, el_top)  # far left only: no centre-bin obstacle
    ms = HorizonBinner(CAM, 10, "earth").measure(side, None, 0.0, pitch)
    assert ms.theta_r_rad == pytest.approx(el_top, abs=pixel_angle) and ms.theta_r_centre_rad is None
    assert (
        HorizonBinner(CAM, 10, "earth").measure(np.ones((H, W), bool), None, 0.0, pitch).theta_r_rad is None
    )


def test_straight_up_and_down_fall_back():
    sky = np.zeros((H, W), bool)
    up = HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, math.pi / 2)
    assert up.mode == "body" and up.s_all == H * W
    down = HorizonBinner(CAM, 10, "earth").measure(sky, None, 0.0, -math.pi / 2)
    assert down.s_all == 0 and down.theta_r_rad is None


def test_bad_masks_raise_input_error():
    b = HorizonBinner(CAM)
    with pytest.raises(InputError, match="sky_mask"):
        b.measure(np.ones((10, 10), bool))
    with pytest.raises(InputError, match="boolean"):
        b.measure(np.ones((H, W), np.uint8))
    with pytest.raises(InputError, match="uncertainty"):
        b.measure(np.ones((H, W), bool), np.zeros((H, W + 1)))
    with pytest.raises(ValueError):
        HorizonBinner(CAM, 10, "sideways")


@pytest.mark.parametrize(
    "roll_deg,pitch_deg,tilt_deg", [(0.0, 0.0, 0.0), (12.0, -7.0, 0.0), (-33.0, 15.0, 0.0), (20.0, 5.0, 12.0)]
)
@pytest.mark.parametrize("mode", ["earth", "body"])
def test_counts_match_an_independent_float64_binning(roll_deg, pitch_deg, tilt_deg, mode):
    """All-obstacle image: the per-bin counts equal a direct computation from the world rays (above the
    horizon = positive elevation) and the horizon's own foot point and tangent (earth) or columns (body)."""
    cam = CameraModel(tilt_rad=math.radians(tilt_deg))
    roll, pitch = math.radians(roll_deg), math.radians(pitch_deg)
    b = HorizonBinner(cam, 10, mode)
    m = b.measure(np.zeros((H, W), bool), None, roll, pitch)
    _, el = world_az_el(cam, roll, pitch)
    uu, vv = np.meshgrid(np.arange(W, dtype=float), np.arange(H, dtype=float))
    if mode == "earth":
        hz = m.horizon
        s = (uu - hz.foot_px[0]) * hz.tangent_px[0] + (vv - hz.foot_px[1]) * hz.tangent_px[1]
        k = np.floor(s / 16.0 + 5.0)
    else:
        k = np.floor((uu + 0.5) / 16.0)
    sel = (el > 0) & (k >= 0) & (k < 10)
    expect = np.bincount(k[sel].astype(int), minlength=10)
    np.testing.assert_array_equal(m.counts, expect)


def test_body_bin_borders_run_from_the_top_to_the_horizon():
    b = HorizonBinner(CAM, 10, "body")
    borders = b.bin_borders(b.horizon(0.0, math.radians(5.0)))
    assert len(borders) == 11
    v_h = CAM.cy + CAM.fy * math.tan(math.radians(5.0))
    for k, (p0, p1) in enumerate(borders):
        assert p0[0] == pytest.approx(-0.5 + 16 * k) and p1[0] == pytest.approx(-0.5 + 16 * k)
        assert sorted([p0[1], p1[1]]) == pytest.approx([-0.5, v_h])
