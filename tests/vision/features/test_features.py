"""The 34 features of section 3.2 on tiny images with hand-computed values."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from ssa_sim.errors import InputError
from ssa_sim.vision.features.compute import compute_features, feature_planes
from ssa_sim.vision.features.spec import ALL_FEATURES, BF_FEATURES, FEATURE_NAMES, feature_index


def solid(colour, h=3, w=3):
    return np.broadcast_to(np.array(colour, np.uint8), (h, w, 3)).copy()


def grey_image(values) -> np.ndarray:
    """RGB image with r = g = b = values; its grey image y8 equals `values` exactly."""
    v = np.asarray(values, np.uint8)
    return np.repeat(v[:, :, None], 3, axis=2)


def feat(img, name):
    return compute_features(img, [feature_index(name)])[:, :, 0]


def at(img, name, r=1, c=1):
    return float(feat(img, name)[r, c])


# --- names ---------------------------------------------------------------------------------------------------


def test_names_cover_1_to_70_and_round_trip():
    # 1..34 the paper's, 35..70 the flight features (features/flight.py)
    assert sorted(FEATURE_NAMES) == list(range(1, 71))
    assert len(set(FEATURE_NAMES.values())) == 70
    for i, n in FEATURE_NAMES.items():
        assert feature_index(n) == i
    assert (
        feature_index("fd_ycbcr") == 33 and feature_index("patch_texture") == 16 and feature_index("i1") == 25
    )
    assert BF_FEATURES == (7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 18, 19, 20, 21, 25, 26, 27, 28, 29, 33, 34)
    with pytest.raises(KeyError):
        feature_index("nope")
    with pytest.raises(KeyError):
        compute_features(solid((1, 2, 3)), [71])


def test_bad_image_is_input_error():
    with pytest.raises(InputError):
        compute_features(np.zeros((4, 4, 3), np.float32), [1])
    with pytest.raises(InputError):
        compute_features(np.zeros((4, 4), np.uint8), [1])


# --- colour --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "colour, hsv",
    [
        ((0, 0, 255), (2 / 3, 1.0, 1.0)),
        ((255, 255, 255), (0.0, 0.0, 1.0)),
        ((128, 128, 128), (0.0, 0.0, 128 / 255)),
        ((255, 0, 0), (0.0, 1.0, 1.0)),
        ((0, 255, 0), (1 / 3, 1.0, 1.0)),
        ((255, 0, 51), (1479 / 1530, 1.0, 1.0)),  # red max, g < b: wraps below 1
        ((128, 191, 255), (445 / 762, 127 / 255, 1.0)),
        ((0, 0, 0), (0.0, 0.0, 0.0)),
    ],
)
def test_hsv_at_known_colours(colour, hsv):
    img = solid(colour)
    got = [at(img, n) for n in ("h", "s", "v")]
    assert got == pytest.approx(hsv, abs=1e-6)
    assert [at(img, n) for n in ("r", "g", "b")] == pytest.approx([c / 255 for c in colour], abs=1e-7)


def test_hsv_matches_opencv_float_conversion():
    rgb = np.random.default_rng(3).integers(0, 256, (40, 50, 3), dtype=np.uint8)
    x = compute_features(rgb, [4, 5, 6])
    ref = cv2.cvtColor(rgb.astype(np.float32) / 255, cv2.COLOR_RGB2HSV)
    dh = np.abs(x[..., 0] - ref[..., 0] / 360)
    dh = np.minimum(dh, 1 - dh)  # hue is circular
    assert dh.max() < 1e-5
    assert np.abs(x[..., 1] - ref[..., 1]).max() < 1e-5 and np.abs(x[..., 2] - ref[..., 2]).max() < 1e-6
    assert x[..., 0].min() >= 0 and x[..., 0].max() < 1


@pytest.mark.parametrize(
    "colour, ycc8",
    [
        # y8 = (4899 r + 9617 g + 1868 b + 8192) >> 14; blue: 484532 >> 14 = 29;
        # cb8 = ((255 - 29) 9241 + 2105344) >> 14 = 255 (clamped); cr8 = ((0 - 29) 11682 + 2105344) >> 14 = 107
        ((0, 0, 255), (29, 255, 107)),
        ((255, 255, 255), (255, 128, 128)),
        ((128, 128, 128), (128, 128, 128)),
        ((0, 153, 255), (119, 205, 43)),
    ],
)
def test_ycbcr_at_known_colours(colour, ycc8):
    img = solid(colour)
    assert [round(at(img, n) * 255, 4) for n in ("y", "cb", "cr")] == list(ycc8)


def test_ycbcr_is_bt601_integer_formula():
    rgb = np.random.default_rng(4).integers(0, 256, (64, 64, 3), dtype=np.uint8)
    r, g, b = (rgb[..., i].astype(np.int64) for i in range(3))
    y8 = (4899 * r + 9617 * g + 1868 * b + 8192) >> 14
    cr8 = np.clip(((r - y8) * 11682 + (128 << 14) + 8192) >> 14, 0, 255)
    cb8 = np.clip(((b - y8) * 9241 + (128 << 14) + 8192) >> 14, 0, 255)
    x = compute_features(rgb, [7, 8, 9])
    tab = np.arange(256, dtype=np.float32) / np.float32(255)
    assert np.array_equal(x[..., 0], tab[y8]) and np.array_equal(x[..., 1], tab[cb8])
    assert np.array_equal(x[..., 2], tab[cr8])
    # luma is the real-valued BT.601 formula rounded (fixed-point coefficients: within 0.51 level)
    assert np.abs(y8 - (0.299 * r + 0.587 * g + 0.114 * b)).max() <= 0.51


def test_grayness():
    half = 128 / 255 - 0.5
    assert at(solid((255, 255, 255)), "grayness") == pytest.approx(2 * half**2, rel=1e-4)
    assert at(solid((0, 0, 255)), "grayness") == pytest.approx(0.5**2 + (107 / 255 - 0.5) ** 2, rel=1e-6)


def test_fisher_at_known_pixels():
    blue = solid((0, 0, 255))
    assert at(blue, "fd_rgb") == pytest.approx(12.40 - 4.62, abs=1e-5)
    assert at(blue, "fd_hsv") == pytest.approx(3.35 * 2 / 3 + 2.55 + 8.58 - 7.51, abs=1e-5)
    assert at(blue, "fd_hs") == pytest.approx(2.77 * 2 / 3 + 0.83 - 1.40, abs=1e-5)
    assert at(blue, "fd_ycbcr") == pytest.approx(8.60 * 29 / 255 + 25.50 - 5.10 * 107 / 255 - 15.45, abs=1e-5)
    assert at(blue, "fd_cbcr") == pytest.approx(19.75 - 4.46 * 107 / 255 - 8.18, abs=1e-5)
    grey = solid((128, 128, 128))
    v = 128 / 255
    assert at(grey, "fd_rgb") == pytest.approx((-3.77 - 1.25 + 12.40) * v - 4.62, abs=1e-5)
    assert at(grey, "fd_hsv") == pytest.approx(8.58 * v - 7.51, abs=1e-5)
    assert at(grey, "fd_ycbcr") == pytest.approx((8.60 + 25.50 - 5.10) * v - 15.45, abs=1e-5)
    # the sky-blue colour scores high, grey low, on every discriminant
    for n in ("fd_rgb", "fd_hsv", "fd_hs", "fd_ycbcr", "fd_cbcr"):
        assert at(blue, n) > 0 > at(grey, n)


# --- patch features ------------------------------------------------------------------------------------------

RAMP5 = (10 * np.arange(25)).reshape(5, 5)  # values 0, 10, ..., 240; centre 120


def test_patch_features_on_a_ramp_centre():
    img = grey_image(RAMP5)
    # the centre's window is the whole 5x5 image
    assert at(img, "patch_mean", 2, 2) == pytest.approx(120 / 255, abs=1e-7)
    var = 100 * 52 / 255**2  # variance of 10 i, i = 0..24: 100 (25^2 - 1) / 12
    assert at(img, "patch_std", 2, 2) == pytest.approx(math.sqrt(var), abs=1e-7)
    assert at(img, "patch_smoothness", 2, 2) == pytest.approx(1 - 1 / (1 + var), abs=1e-7)
    assert at(img, "patch_third_moment", 2, 2) == pytest.approx(0.0, abs=1e-9)  # symmetric
    # 10 bins of width 25.5 grey levels: counts 3,3,2,3,2,3,2,3,2,2
    counts = np.array([3, 3, 2, 3, 2, 3, 2, 3, 2, 2]) / 25
    assert at(img, "patch_uniformity", 2, 2) == pytest.approx(65 / 625, abs=1e-7)
    assert at(img, "patch_entropy", 2, 2) == pytest.approx(-(counts * np.log(counts)).sum(), abs=1e-6)
    # sum |10 i - 120| = 10 * 2 * (1 + ... + 12) = 1560; x = 1560 / (24 * 255)
    assert at(img, "patch_texture", 2, 2) == pytest.approx(1560 / 6120, abs=1e-7)


def test_patch_features_two_valued():
    v = np.zeros((5, 5), np.uint8)
    v.flat[12:] = 255  # 13 pixels of 255 (the centre among them), 12 of 0
    img = grey_image(v)
    p = 13 / 25
    assert at(img, "patch_mean", 2, 2) == pytest.approx(p, abs=1e-7)
    assert at(img, "patch_std", 2, 2) == pytest.approx(math.sqrt(p * (1 - p)), abs=1e-7)
    assert at(img, "patch_third_moment", 2, 2) == pytest.approx(p * (1 - p) ** 3 - (1 - p) * p**3, abs=1e-8)
    assert at(img, "patch_uniformity", 2, 2) == pytest.approx(p**2 + (1 - p) ** 2, abs=1e-7)
    assert at(img, "patch_entropy", 2, 2) == pytest.approx(
        -(p * math.log(p) + (1 - p) * math.log(1 - p)), abs=1e-6
    )
    assert at(img, "patch_texture", 2, 2) == pytest.approx(0.5, abs=1e-7)  # 12 of 24 differ by 255


def test_flat_patch():
    img = solid((77, 77, 77), 7, 7)
    for n, want in [
        ("patch_std", 0),
        ("patch_smoothness", 0),
        ("patch_third_moment", 0),
        ("patch_texture", 0),
        ("patch_uniformity", 1),
        ("patch_entropy", 0),
        ("patch_mean", 77 / 255),
    ]:
        assert np.allclose(feat(img, n), want, atol=1e-7), n


def test_float32_division_equals_double_division_for_patch_mean_and_texture():
    # the contract writes f32(k / D) in double; the code divides in float32: identical for every k
    for top, d in ((6375, 6375), (6120, 6120), (625, 625)):  # patch mean, texture, uniformity
        k = np.arange(top + 1)
        assert np.array_equal((k / float(d)).astype(np.float32), k.astype(np.float32) / np.float32(d))


def _reflect101(i: int, n: int) -> int:
    while i < 0 or i >= n:
        i = -i if i < 0 else 2 * (n - 1) - i
    return i


def test_patch_features_match_brute_force_with_reflect101_borders():
    rng = np.random.default_rng(5)
    g = rng.integers(0, 256, (7, 9)).astype(np.uint8)
    img = grey_image(g)
    names = [
        "patch_mean",
        "patch_std",
        "patch_smoothness",
        "patch_third_moment",
        "patch_uniformity",
        "patch_entropy",
        "patch_texture",
    ]
    x = compute_features(img, [feature_index(n) for n in names]).astype(np.float64)
    h, w = g.shape
    for r in range(h):
        for c in range(w):
            win = np.array(
                [
                    g[_reflect101(r + dr, h), _reflect101(c + dc, w)]
                    for dr in range(-2, 3)
                    for dc in range(-2, 3)
                ],
                np.float64,
            )
            p = win / 255
            m = p.mean()
            s2 = ((p - m) ** 2).mean()
            bins = np.minimum((10 * win.astype(int)) // 255, 9)
            prob = np.bincount(bins, minlength=10) / 25
            nz = prob[prob > 0]
            want = [
                m,
                math.sqrt(s2),
                1 - 1 / (1 + s2),
                ((p - m) ** 3).mean(),
                (prob**2).sum(),
                -(nz * np.log(nz)).sum(),
                np.abs(p - g[r, c] / 255).sum() / 24,
            ]
            np.testing.assert_allclose(x[r, c], want, rtol=1e-5, atol=1e-7, err_msg=f"pixel {(r, c)}")


# --- position and gradients ----------------------------------------------------------------------------------


def test_relative_y():
    y = feat(solid((5, 5, 5), 4, 3), "rel_y")
    assert np.array_equal(y, np.array([[0.0] * 3, [0.25] * 3, [0.5] * 3, [0.75] * 3], np.float32))


def test_gradients_on_a_horizontal_ramp():
    img = grey_image(np.tile([0, 10, 30, 60, 100], (4, 1)))
    dx = feat(img, "dx")[0]
    # |p(x-1) - p(x+1)|; reflect-101 makes the edge columns compare p(1) with p(1) (resp. p(3) with p(3))
    assert dx.tolist() == pytest.approx([0, 30 / 255, 50 / 255, 70 / 255, 0], abs=1e-7)
    assert np.all(feat(img, "dy") == 0)
    assert np.array_equal(feat(img, "dg"), feat(img, "dx"))
    assert feat(img, "rdg")[0].tolist() == pytest.approx([0, 3 / 7, 5 / 7, 1, 0], abs=1e-7)
    flat = solid((9, 9, 9), 4, 4)
    assert np.all(feat(flat, "rdg") == 0)  # max dg is 0: guarded


def test_vertical_gradient_and_combined():
    g = np.array([[0, 0, 0], [40, 40, 40], [100, 100, 100], [0, 0, 0]])
    g[:, 1] += 50  # also a horizontal step
    img = grey_image(g)
    dy = feat(img, "dy")[:, 0]
    assert dy.tolist() == pytest.approx([0, 100 / 255, 40 / 255, 0], abs=1e-7)
    dx = feat(img, "dx")
    assert np.allclose(dx, 0)  # columns 0 and 2 are equal, so the central difference at column 1 is 0
    assert np.allclose(feat(img, "dg"), feat(img, "dy"))


def test_blue_spectrum_gradients():
    sky, grey, dim = (0, 153, 255), (128, 128, 128), (0, 20, 35)  # H = 0.567 with V = 1; dim has V < 0.15
    img = np.array([[sky, grey, grey, dim, grey]] * 3, np.uint8)
    dbx = feat(img, "dbx")[1]
    # J = S (1) at the sky pixel only; the dim blue pixel is masked out by V > 0.15
    assert dbx.tolist() == pytest.approx([0, 1, 0, 0, 0], abs=1e-7)
    assert np.all(feat(img, "dby") == 0)
    img2 = np.array([[grey] * 3, [(128, 191, 255)] * 3, [grey] * 3, [grey] * 3], np.uint8)
    dby = feat(img2, "dby")[:, 1]
    s = 127 / 255
    assert dby.tolist() == pytest.approx([0, 0, s, 0], abs=1e-6)  # signed: p(y-1) - p(y+1)
    img3 = img2[::-1].copy()
    assert feat(img3, "dby")[:, 1].tolist() == pytest.approx([0, -s, 0, 0], abs=1e-6)
    assert feat(img3, "dbg")[:, 1].tolist() == pytest.approx([0, s, 0, 0], abs=1e-6)


# --- illuminance percentiles ---------------------------------------------------------------------------------


def test_relative_illuminance():
    vals = (10 * np.arange(16)).reshape(4, 4)  # 0 .. 150
    img = grey_image(vals)
    p75 = np.percentile(vals, 75, method="lower")
    assert p75 == 110  # sorted index floor(0.75 * 15) = 11
    assert np.allclose(feat(img, "i1"), vals / 110, atol=1e-6)
    assert np.allclose(feat(img, "i2"), vals / 1.0)  # min is 0: guarded to 1 grey level
    img5 = grey_image(vals + 5)
    assert np.allclose(feat(img5, "i2"), (vals + 5) / 5, atol=1e-6)
    assert np.allclose(feat(img5, "i1"), (vals + 5) / 115, atol=1e-6)
    black = solid((0, 0, 0), 4, 4)
    assert np.all(feat(black, "i1") == 0) and np.all(np.isfinite(feat(black, "i2")))


def test_percentile_matches_numpy_lower_on_random_images():
    rng = np.random.default_rng(6)
    for shape in [(5, 7), (12, 16), (30, 1 + 30)]:
        g = rng.integers(1, 256, shape).astype(np.uint8)
        p75 = np.percentile(g, 75, method="lower")
        assert np.allclose(feat(grey_image(g), "i1"), g / float(p75), atol=1e-6)


# --- corners -------------------------------------------------------------------------------------------------


def test_corners_at_a_checkerboard_corner_and_a_flat_patch():
    g = np.zeros((21, 21), np.uint8)
    g[:10, :10] = 255
    g[11:, 11:] = 255
    g[10, :] = g[:, 10] = 128
    img = grey_image(g)
    harris, shi = feat(img, "harris"), feat(img, "shi_tomasi")
    assert harris[10, 10] > 1e-3 and shi[10, 10] > 1e-2
    assert harris[3, 3] == 0 and shi[3, 3] == 0  # flat
    edge = grey_image(np.where(np.arange(21)[None, :] < 10, 0, 255).repeat(21, 0).astype(np.uint8))
    assert feat(edge, "harris")[10, 10] < 0  # an edge: one large eigenvalue
    assert abs(feat(edge, "shi_tomasi")[10, 10]) < 1e-6


def test_corners_match_opencv():
    rng = np.random.default_rng(7)
    img = cv2.GaussianBlur(rng.integers(0, 256, (30, 40, 3), dtype=np.uint8), (5, 5), 1.5)
    grey = feat(img, "y")
    x = compute_features(img, [27, 28])
    ref_h = cv2.cornerHarris(grey, 3, 3, 0.04)
    ref_s = cv2.cornerMinEigenVal(grey, 3, 3)
    assert np.abs(x[..., 0] - ref_h).max() <= 1e-5 * np.abs(ref_h).max()
    assert np.abs(x[..., 1] - ref_s).max() <= 1e-5 * np.abs(ref_s).max()


# --- API -------------------------------------------------------------------------------------------------------


def test_subsets_equal_columns_of_the_full_set():
    rng = np.random.default_rng(8)
    img = cv2.GaussianBlur(rng.integers(0, 256, (24, 32, 3), dtype=np.uint8), (5, 5), 1.0)
    full = compute_features(img, ALL_FEATURES)
    assert full.shape == (24, 32, 34) and full.dtype == np.float32 and np.isfinite(full).all()
    for ids in ([33, 34, 16, 9, 25], [16], [34, 7, 16, 7], list(BF_FEATURES), [31, 22, 28]):
        sub = compute_features(img, ids)
        assert np.array_equal(sub, full[:, :, [i - 1 for i in ids]]), ids
        buf = np.full((24, 32, len(ids)), np.nan, np.float32)
        assert compute_features(img, ids, out=buf) is buf and np.array_equal(buf, sub)
        planes = feature_planes(img, ids)
        assert all(np.array_equal(p, full[:, :, i - 1]) for p, i in zip(planes, ids, strict=True))
    assert compute_features(img, []).shape == (24, 32, 0)
    with pytest.raises(ValueError):
        compute_features(img, [1, 2], out=np.empty((24, 32, 3), np.float32))


def test_works_at_the_camera_size():
    img = np.random.default_rng(9).integers(0, 256, (120, 160, 3), dtype=np.uint8)
    x = compute_features(img, ALL_FEATURES)
    assert x.shape == (120, 160, 34) and np.isfinite(x).all()
    unit = [i - 1 for i in (*range(1, 13), 14, 16, 17, 18, 19, 21)]  # features with values in [0, 1]
    assert x[..., unit].min() >= 0 and x[..., unit].max() <= 1
    assert 0 <= x[..., 14].min() and x[..., 14].max() <= math.log(10) + 1e-6  # entropy of 10 bins
    assert (
        x[..., 19].max() <= 2 and x[..., 23].max() <= 2 and x[..., 21].min() >= -1 and x[..., 22].max() <= 1
    )
