"""The post-render camera model (ssa_sim.render.camera_effects): presets, determinism, each effect."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from ssa_sim.errors import InputError
from ssa_sim.render import camera_effects as ce
from ssa_sim.render.camera_effects import CameraEffects
from ssa_sim.render.camera_effects_config import (
    PRESET_HELP,
    PRESETS,
    CameraEffectsConfig,
    parse_effects,
)

DT = 1.0 / 30.0


def scene(seed: int = 0, sky_rows: int = 50) -> np.ndarray:
    """A textured 160x120 frame: bright sky above `sky_rows`, mid-grey ground with grain below."""
    rng = np.random.default_rng(seed)
    img = np.empty((120, 160, 3), np.uint8)
    img[:sky_rows] = (200, 215, 235)
    img[sky_rows:] = np.clip(rng.normal(110, 20, (120 - sky_rows, 160, 3)), 0, 255).astype(np.uint8)
    return img


def run(
    cfg: CameraEffectsConfig, frames: list[np.ndarray], seed: int = 1, rates=(0.0, 0.0, 0.0)
) -> list[np.ndarray]:
    fx = CameraEffects(cfg, seed)
    return [
        fx.apply(
            f.copy(), dt_s=DT, body_rates_radps=rates, velocity_body_mps=(15.0, 0.0, 0.0), depth_m=None
        ).copy()
        for f in frames
    ]


def only(**kw) -> CameraEffectsConfig:
    """ideal + the given overrides: one effect at a time."""
    return CameraEffectsConfig(preset="ideal", **kw)


def test_presets_listed_and_valid():
    assert set(PRESETS) == {"ideal", "uav_cmos", "analog_link"}
    for name, vals in PRESETS.items():
        # every preset value is inside the schema's ranges
        CameraEffectsConfig(preset=name, **vals)
        assert name in PRESET_HELP


def test_ideal_is_identity_and_draws_nothing(monkeypatch):
    def no_rng(*a, **k):
        raise AssertionError("ideal drew a random stream")

    monkeypatch.setattr(ce, "child_rng", no_rng)
    fx = CameraEffects(CameraEffectsConfig(), seed=3)
    img = scene()
    ref = img.copy()
    out = fx.apply(
        img,
        dt_s=DT,
        body_rates_radps=(1.0, 1.0, 1.0),
        velocity_body_mps=(20.0, 1.0, 1.0),
        depth_m=np.full((120, 160), 50.0, np.float32),
    )
    assert out is img and np.array_equal(out, ref)
    mask = np.zeros((120, 160), bool)
    assert fx.warp_mask(mask) is mask


@pytest.mark.parametrize("preset", ["uav_cmos", "analog_link"])
def test_same_seed_same_frames_bit_for_bit(preset):
    frames = [scene(k) for k in range(8)]
    cfg = CameraEffectsConfig(preset=preset)
    a, b = run(cfg, frames, seed=5, rates=(0.3, 0.5, 0.4)), run(cfg, frames, seed=5, rates=(0.3, 0.5, 0.4))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    c = run(cfg, frames, seed=6, rates=(0.3, 0.5, 0.4))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))
    # reset(seed) restarts the same sequence
    fx = CameraEffects(cfg, 5)
    first = [fx.apply(f.copy(), dt_s=DT, body_rates_radps=(0.3, 0.5, 0.4)).copy() for f in frames[:3]]
    fx.reset(5)
    again = [fx.apply(f.copy(), dt_s=DT, body_rates_radps=(0.3, 0.5, 0.4)).copy() for f in frames[:3]]
    assert all(np.array_equal(x, y) for x, y in zip(first, again, strict=True))


@pytest.mark.parametrize(
    "field,value",
    [
        ("exposure_time_s", -0.001),
        ("jpeg_quality", 101),
        ("jpeg_quality", 0),
        ("vignetting", 1.0),
        ("saturation", -0.1),
        ("preset", "gopro"),
    ],
)
def test_out_of_range_rejected(field, value):
    with pytest.raises(ValidationError):
        CameraEffectsConfig(**{field: value})


def test_parse_effects_names_file_and_field():
    with pytest.raises(InputError) as e:
        parse_effects("gopro", "exp.yaml")
    assert e.value.one_line().startswith("exp.yaml: preset: unknown camera preset 'gopro'")
    with pytest.raises(InputError) as e:
        parse_effects({"preset": "uav_cmos", "jpeg_quality": 300}, "exp.yaml")
    assert e.value.one_line().startswith("exp.yaml: jpeg_quality:")
    with pytest.raises(InputError) as e:
        parse_effects({"exposure_time_s": -1}, "exp.yaml")
    assert "exp.yaml: exposure_time_s:" in e.value.one_line()
    assert parse_effects("analog_link").preset == "analog_link"
    assert parse_effects({"preset": "uav_cmos", "jpeg_quality": 80}).jpeg_quality == 80


def test_auto_exposure_bright_sky_darkens_ground():
    cfg = only(ae_target=0.45, ae_max_gain=8.0)
    little_sky, much_sky = scene(0, sky_rows=10), scene(0, sky_rows=100)
    g1 = run(cfg, [little_sky])[0][110:].mean()
    g2 = run(cfg, [much_sky])[0][110:].mean()
    assert g2 < g1 - 15  # same ground, darker under a frame full of bright sky


def test_auto_exposure_lags():
    cfg = only(ae_target=0.45, ae_max_gain=8.0, ae_tau_s=0.5)
    dark, bright = scene(0, sky_rows=5), scene(0, sky_rows=110)
    fx = CameraEffects(cfg, 0)
    fx.apply(dark.copy(), dt_s=DT)
    settled_dark = fx.gain
    gains = []
    for _ in range(60):
        fx.apply(bright.copy(), dt_s=DT)
        gains.append(fx.gain)
    fx2 = CameraEffects(cfg, 0)
    fx2.apply(bright.copy(), dt_s=DT)
    settled_bright = fx2.gain
    assert settled_dark > settled_bright
    assert gains[0] > 0.8 * settled_dark + 0.2 * settled_bright  # one frame later: still near the old gain
    assert abs(np.log(gains[-1] / settled_bright)) < 0.05  # 2 s = 4 tau later: settled
    assert all(a >= b for a, b in zip(gains, gains[1:], strict=False))  # monotone approach


def test_noise_adds_variance_not_bias():
    flat = np.full((120, 160, 3), 120, np.uint8)
    out = run(only(shot_noise_dn=4.0, read_noise_dn=3.0, ae_max_gain=1.0), [flat])[0].astype(float)
    assert 4.0 < out.std() < 6.0  # hypot(4, 3) = 5
    assert abs(out.mean() - 120) < 0.5


def test_motion_blur_follows_yaw_rate():
    img = np.zeros((120, 160, 3), np.uint8)
    img[:, 80:] = 255  # a vertical edge
    cfg = only(exposure_time_s=0.02)
    still = run(cfg, [img], rates=(0.0, 0.0, 0.0))[0]
    yawing = run(cfg, [img], rates=(0.0, 0.0, 3.0))[0]  # 3 rad/s x 20 ms x 80 px = 4.8 px of smear
    pitching = run(cfg, [img], rates=(0.0, 3.0, 0.0))[0]

    def edge_width(f):
        row = f[60, :, 0].astype(int)
        return int(((row > 10) & (row < 245)).sum())

    assert edge_width(still) == 0
    assert edge_width(yawing) >= 3
    assert edge_width(pitching) == 0  # pitch smears vertically, along the edge


def test_vignetting_darkens_corners():
    flat = np.full((120, 160, 3), 180, np.uint8)
    out = run(only(vignetting=0.5), [flat])[0].astype(float)
    assert out[58:62, 78:82].mean() > 178
    assert out[:4, :4].mean() < 180 * 0.5 ** (1 / 2.2) + 3


def test_jpeg_quality_matters():
    import cv2

    img = cv2.GaussianBlur(scene(3), (0, 0), 2.0)  # smooth: 4:2:0 chroma subsampling alone loses little
    e10 = np.abs(run(only(compression="jpeg", jpeg_quality=10), [img])[0].astype(int) - img).mean()
    e95 = np.abs(run(only(compression="jpeg", jpeg_quality=95), [img])[0].astype(int) - img).mean()
    assert e10 > 2 * e95 > 0


def test_distortion_moves_image_and_mask_together():
    img = np.zeros((120, 160, 3), np.uint8)
    img[:40] = 255
    mask = np.zeros((120, 160), bool)
    mask[:40] = True
    fx = CameraEffects(only(distortion_k1=-0.2), 0)
    out = fx.apply(img.copy(), dt_s=DT)
    warped = fx.warp_mask(mask)
    assert not np.array_equal(warped, mask)  # the straight horizon bends
    assert ((out[..., 0] > 127) == warped).mean() > 0.995
    assert np.array_equal(
        warped[[0, 0, -1, -1], [0, -1, 0, -1]], mask[[0, 0, -1, -1], [0, -1, 0, -1]]
    )  # corners stay


def test_analog_link_faults_happen():
    frames = [scene(k) for k in range(40)]
    out = run(CameraEffectsConfig(preset="analog_link", dropout_prob=0.5, noise_band_rate=2.0), frames)
    # dropout rows are snow: grey-level with no colour and high row-to-row variance
    snowy = sum(int(np.abs(np.diff(o[-5:, :, 0].astype(int), axis=1)).mean() > 40) for o in out)
    assert 5 <= snowy <= 35


def _jpeg_reference(rgb: np.ndarray, quality: int) -> np.ndarray:
    import cv2

    ok, buf = cv2.imencode(
        ".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [int(cv2.IMWRITE_JPEG_QUALITY), quality]
    )
    return cv2.cvtColor(cv2.imdecode(buf, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def test_jpeg_sees_rgb_as_rgb():
    # the codec takes BGR: a saturated red and a blue patch must come back as red and blue (with the
    # channels swapped, the luma weights of R and B are exchanged and the 4:2:0 chroma bleeds wrongly)
    img = scene(4)
    img[:30, :80] = (230, 20, 20)
    img[:30, 80:] = (20, 20, 230)
    out = run(only(compression="jpeg", jpeg_quality=60), [img])[0]
    assert np.array_equal(out, _jpeg_reference(img, 60))
    assert out[5:25, 5:75, 0].mean() > 200 and out[5:25, 85:155, 2].mean() > 200


def test_jpeg_after_the_colour_matrix_needs_no_conversion():
    # with the colour stage on, the matrix writes B, G, R for the codec: the same bytes as converting
    import cv2

    img = scene(5)
    sat = 1.3
    out = run(only(compression="jpeg", jpeg_quality=50, saturation=sat), [img])[0]
    m = (sat * np.eye(3) + (1 - sat) * np.tile(ce._LUMA, (3, 1))).astype(np.float32)
    assert np.array_equal(out, _jpeg_reference(cv2.transform(img, m), 50))
