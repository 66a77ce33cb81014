"""Seeded augmentations: roll with an ignored border, exposure, haze, white balance."""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.vision.augment import (
    HAZE_RGB,
    AugmentParams,
    augment,
    augment_set,
    exposure,
    haze,
    rotate,
    white_balance,
)
from ssa_sim.vision.datasets import LabelledImage


def scene(h=40, w=40, seed=0):
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    mask = np.zeros((h, w), np.uint8)
    mask[: h // 2] = 255
    return rgb, mask


def test_rotate_zero_is_identity():
    rgb, mask = scene()
    r, m = rotate(rgb, mask, 0.0)
    assert np.array_equal(r, rgb) and np.array_equal(m, mask)


def test_rotate_quarter_turn_moves_the_horizon():
    rgb, mask = scene()
    _, m = rotate(rgb, mask, math.pi / 2)
    # positive roll turns the picture counter-clockwise: the sky (top) moves to the left half
    core = m[2:-2, 2:-2]
    assert np.all(core[:, :16] == 255) and np.all(core[:, 20:] == 0)
    assert np.array_equal(m[:, :19] == 255, np.rot90(mask == 255)[:, :19])


def test_rotate_marks_the_invented_border_ignored():
    rgb, mask = scene()
    r, m = rotate(rgb, mask, math.radians(30))
    assert m[0, 0] == 128 and m[-1, -1] == 128 and m[0, -1] == 128 and m[-1, 0] == 128
    assert m[20, 20] in (0, 255) and set(np.unique(m)) <= {0, 128, 255}
    assert 0.05 < np.mean(m == 128) < 0.5
    assert r.dtype == np.uint8 and r.shape == rgb.shape
    assert np.array_equal(mask, scene()[1])  # inputs untouched


def test_exposure():
    rgb, _ = scene()
    assert np.array_equal(exposure(rgb, 0.0), rgb)
    brighter = exposure(rgb, 1.0)
    assert brighter.astype(int).mean() > rgb.astype(int).mean()
    assert np.all(brighter >= rgb)
    # one stop doubles linear light: mid grey 128 -> 255 * (2 (128/255)^2.2)^(1/2.2)
    grey = np.full((2, 2, 3), 128, np.uint8)
    assert int(exposure(grey, 1.0)[0, 0, 0]) == round(255 * (2 * (128 / 255) ** 2.2) ** (1 / 2.2))
    assert np.all(exposure(np.full((2, 2, 3), 250, np.uint8), 2.0) == 255)


def test_haze_ramp():
    rgb = np.zeros((11, 4, 3), np.uint8)
    assert np.array_equal(haze(rgb, 0.0), rgb)
    assert np.all(haze(rgb, 1.0, falloff=0.0) == np.array(HAZE_RGB, np.uint8))
    h = haze(rgb, 0.5, falloff=1.0)
    # alpha = 0.5 at the top row, 0 at the bottom row, linear in between
    assert h[0, 0].tolist() == [round(0.5 * c) for c in HAZE_RGB]
    assert h[-1, 0].tolist() == [0, 0, 0]
    assert h[5, 0].tolist() == [round(0.25 * c) for c in HAZE_RGB]


def test_white_balance():
    rgb, _ = scene()
    assert np.array_equal(white_balance(rgb, (1.0, 1.0, 1.0)), rgb)
    warm = white_balance(rgb, (1.2, 1.0, 0.8))
    assert np.all(warm[..., 0] >= rgb[..., 0]) and np.all(warm[..., 2] <= rgb[..., 2])
    assert np.array_equal(warm[..., 1], rgb[..., 1])


def test_augment_is_seeded_and_keeps_mask_values():
    rgb, mask = scene()
    s = LabelledImage("a", rgb, mask)
    always = AugmentParams(p_roll=1, p_exposure=1, p_haze=1, p_wb=1)
    a1 = augment(s, np.random.default_rng(5), always)
    a2 = augment(s, np.random.default_rng(5), always)
    a3 = augment(s, np.random.default_rng(6), always)
    assert np.array_equal(a1.rgb, a2.rgb) and np.array_equal(a1.mask, a2.mask)
    assert not np.array_equal(a1.rgb, a3.rgb)
    assert set(np.unique(a1.mask)) <= {0, 128, 255} and np.any(a1.mask == 128)
    never = AugmentParams(p_roll=0, p_exposure=0, p_haze=0, p_wb=0)
    a0 = augment(s, np.random.default_rng(5), never)
    assert np.array_equal(a0.rgb, rgb) and np.array_equal(a0.mask, mask)
    out = augment_set([s], 2, np.random.default_rng(0))
    assert [x.name for x in out] == ["a", "a@aug0", "a@aug1"]
