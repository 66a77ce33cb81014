"""The camera model's speed-ups (issue 12) changed no output byte and no random draw.

The golden digests were computed at 886dfa5, before the first speed-ups, and recomputed once, on
purpose, when the output changed (issue 12, camera realism round 2): JPEG now receives BGR (it had been
given RGB, so its luma weights and chroma planes saw swapped channels), the noise bank holds three
frames of float32 normals instead of six of float64 (the draws differ), and the uav_cmos preset was
re-tuned on horizon_uav/train. `ideal` and `ideal_blur_vignette_wb` (no noise, no JPEG) kept their
digests. Cases with noise or JPEG are to be recomputed only for such a deliberate change, from the
code that makes it: sha256 over every `apply` output
(the image bytes), both `warp_mask` outputs (bool and uint8), the exposure gain (float64 bytes) and,
after the last frame, one more draw from the effects' stream (so the draws were the same, in the
same order). Inputs: seeded synthetic 160x120 frames (sky above a tilted horizon, textured ground,
depth inf in the sky) with one 96x64 frame in the middle (the per-size tables are rebuilt), body rates
and velocities that switch the motion blur off, near the half-pixel threshold and on, dt 1/30 with
some 0 and 1/15 steps, a reset in the middle. Computed with OpenCV 5.1.0 (libjpeg-turbo 3.1.2) and
NumPy 2.4.6; another JPEG codec may encode differently, and then these digests have to be recomputed
from the code of the last deliberate change, not from a speed-up.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from ssa_sim.render.camera_effects import CameraEffects
from ssa_sim.render.camera_effects_config import CameraEffectsConfig

FRAMES = 40


def inputs(seed: int, rate_std: float, vel_std: float, depth_spread: float):
    """Frames, depths, rates, velocities and dt of one case (the same for every implementation)."""
    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[0:120, 0:160]
    out = []
    for k in range(FRAMES):
        h, w = (64, 96) if k == FRAMES // 2 else (120, 160)
        y, x = yy[:h, :w], xx[:h, :w]
        horizon = h * rng.uniform(0.2, 0.8) + (x - w / 2) * rng.uniform(-0.4, 0.4)
        sky = y < horizon
        img = np.empty((h, w, 3), np.uint8)
        top = rng.uniform(120, 250, 3)
        img[:] = np.clip(top - 0.3 * y[..., None] + rng.normal(0, 2.0, (h, w, 3)), 0, 255).astype(np.uint8)
        ground = np.clip(rng.normal(rng.uniform(40, 160), 25, (h, w, 3)), 0, 255).astype(np.uint8)
        img[~sky] = ground[~sky]
        near = rng.uniform(3.0, 60.0)
        depth = np.where(sky, np.inf, near * (1.0 + depth_spread * rng.random((h, w)))).astype(np.float32)
        dt = [1 / 30, 1 / 30, 1 / 30, 0.0, 1 / 15][k % 5]
        out.append((img, sky, depth, tuple(rng.normal(0, rate_std, 3)), tuple(rng.normal(0, vel_std, 3)), dt))
    return out


def digest(
    cfg: CameraEffectsConfig, seed: int, rate_std: float, vel_std: float, spread: float, fx: float | None
) -> str:
    h = hashlib.sha256()
    cam = CameraEffects(cfg, seed)
    if fx is not None:
        cam.set_focal(fx)
    last = None
    for k, (img, sky, depth, rates, vel, dt) in enumerate(inputs(seed, rate_std, vel_std, spread)):
        if k == FRAMES // 2 + 5:
            cam.reset(seed + 1)
        src = img.copy()
        out = cam.apply(src, dt_s=dt, body_rates_radps=rates, velocity_body_mps=vel, depth_m=depth)
        assert np.array_equal(src, img)  # the rendered frame is not written to
        assert last is None or not np.shares_memory(out, last)  # the caller may keep its frames
        last = out
        h.update(np.ascontiguousarray(out).tobytes())
        h.update(np.ascontiguousarray(cam.warp_mask(sky)).tobytes())
        h.update(np.ascontiguousarray(cam.warp_mask(sky.astype(np.uint8) * 255)).tobytes())
        h.update(np.float64(cam.gain).tobytes())
    if cam._rng is not None:
        h.update(np.float64(cam._rng.random()).tobytes())
    return h.hexdigest()[:16]


CASES = {
    # name: (config, seed, std of the body rates (rad/s) and of the velocity (m/s), spread of the
    # ground's depth (max / min - 1), focal length in px or None for the 90 deg default)
    "ideal": (CameraEffectsConfig(preset="ideal"), 0, 0.3, 1.0, 40.0, None),
    "uav_cmos": (CameraEffectsConfig(preset="uav_cmos"), 1, 0.3, 1.0, 40.0, 80.0),
    # nearly uniform depth: the blur's bound from the nearest depth is tight around half a pixel
    "uav_cmos_blur_threshold": (CameraEffectsConfig(preset="uav_cmos"), 2, 1.2, 4.0, 0.02, 80.0),
    "uav_cmos_fast": (CameraEffectsConfig(preset="uav_cmos"), 3, 3.0, 6.0, 40.0, 100.0),
    "uav_cmos_no_jpeg_grain_lens": (
        CameraEffectsConfig(preset="uav_cmos", compression="none", noise_grain_px=0.8, distortion_k1=-0.1),
        4,
        0.5,
        2.0,
        40.0,
        None,
    ),
    "analog_link": (CameraEffectsConfig(preset="analog_link"), 5, 0.3, 1.0, 40.0, 80.0),
    "analog_link_faults_jpeg": (
        CameraEffectsConfig(preset="analog_link", noise_band_rate=2.0, dropout_prob=0.3, compression="jpeg"),
        6,
        1.0,
        3.0,
        40.0,
        80.0,
    ),
    "ideal_blur_vignette_wb": (
        CameraEffectsConfig(
            preset="ideal", exposure_time_s=0.02, vignetting=0.3, wb_drift=0.1, saturation=0.7
        ),
        7,
        1.0,
        2.0,
        40.0,
        None,
    ),
}

GOLDEN = {
    "ideal": "9c146dc7afe2cdc4",
    "uav_cmos": "c3659e2cb9b3c37a",
    "uav_cmos_blur_threshold": "60dccb8921026a9c",
    "uav_cmos_fast": "38926fc44a456005",
    "uav_cmos_no_jpeg_grain_lens": "3391b3eb02e745bf",
    "analog_link": "fd5a7e8ec65b0e86",
    "analog_link_faults_jpeg": "9831a98ae05a9b1c",
    "ideal_blur_vignette_wb": "c72d2431d7ab0351",
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_outputs_and_draws_as_before_the_speed_ups(name):
    assert digest(*CASES[name]) == GOLDEN[name]
