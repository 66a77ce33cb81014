"""Classic baselines on synthetic images (blue sky on top, green ground below)."""

from __future__ import annotations

import numpy as np
import pytest

from ssa_sim.vision.baselines import (
    BASELINE_DEFAULTS,
    BASELINE_PARAM_RANGES,
    BASELINES,
    fisher_rgb,
    fisher_threshold,
    hsv_hand,
    otsu_blue,
    otsu_gray,
)


def sky_over_ground(h=40, w=50, horizon=16, noise=6.0, seed=0):
    rng = np.random.default_rng(seed)
    img = np.empty((h, w, 3), np.float64)
    img[:horizon] = (110, 160, 235)  # blue sky
    img[horizon:] = (60, 110, 40)  # green ground
    img += rng.normal(0, noise, img.shape)
    truth = np.zeros((h, w), bool)
    truth[:horizon] = True
    return np.clip(np.round(img), 0, 255).astype(np.uint8), truth


def iou(a, b):
    return np.count_nonzero(a & b) / np.count_nonzero(a | b)


@pytest.mark.parametrize("name", sorted(BASELINES))
def test_each_baseline_finds_a_clean_sky(name):
    img, truth = sky_over_ground(horizon=16)  # 40 % sky
    mask = BASELINES[name](img)
    assert mask.dtype == bool and mask.shape == truth.shape
    assert iou(mask, truth) > 0.95
    assert np.array_equal(BASELINES[name](img, BASELINE_DEFAULTS[name]), mask)


@pytest.mark.parametrize("name", sorted(BASELINES))
def test_every_sweep_parameter_gives_a_mask(name):
    img, _ = sky_over_ground()
    fracs = [BASELINES[name](img, p).mean() for p in BASELINE_PARAM_RANGES[name]]
    assert all(0 <= f <= 1 for f in fracs)
    # the sweep runs from permissive to strict: the sky fraction never grows along it (monotone here)
    assert all(b <= a + 1e-12 for a, b in zip(fracs, fracs[1:], strict=False))
    assert fracs[0] > fracs[-1]


def test_hsv_hand_rule():
    img = np.array([[(40, 80, 250), (25, 50, 160), (250, 80, 40), (200, 200, 200)]] * 3, np.uint8)
    # bright blue: sky; darker blue (V = 160/250 < 0.7): not sky; bright red, grey: wrong hue
    assert hsv_hand(img).tolist() == [[True, False, False, False]] * 3
    assert hsv_hand(img, 0.6).tolist() == [[True, True, False, False]] * 3


def test_otsu_offset_shifts_the_threshold():
    img, truth = sky_over_ground()
    base = otsu_blue(img)
    assert np.all(otsu_blue(img, 20) <= base) and np.all(otsu_blue(img, -20) >= base)
    assert iou(otsu_gray(img), truth) > 0.95
    assert not otsu_blue(img, 255).any()  # nothing is above 255


def test_fisher_threshold_prefers_the_valley():
    rng = np.random.default_rng(1)
    low = rng.normal(-2.0, 0.2, 5000)
    high = rng.normal(3.0, 0.2, 5000)
    fd = np.concatenate([low, high]).astype(np.float32)
    # presumed 40 % sky puts the first guess inside the upper mode; the valley lies within the window
    t = fisher_threshold(fd, 0.4)
    assert -1.0 < t < 2.0
    t2 = fisher_threshold(fd, 0.5)
    assert -1.0 < t2 < 2.0
    # a presumption far from the truth (5 % sky) keeps the search inside the upper mode's tail
    assert fisher_threshold(fd, 0.05) > 2.0


def test_fisher_rgb_on_flat_image_is_empty():
    img = np.full((10, 10, 3), 120, np.uint8)
    assert not fisher_rgb(img).any()


def test_fisher_rgb_depends_on_the_presumed_proportion():
    img, truth = sky_over_ground(horizon=6)  # 15 % sky
    assert iou(fisher_rgb(img, 0.2), truth) > 0.9  # a fitting presumption finds the valley
    loose = fisher_rgb(img)  # presuming 50 % cuts inside the ground: full recall, low precision
    assert np.all(loose[truth]) and np.count_nonzero(loose & truth) / np.count_nonzero(loose) < 0.5
