"""`camera.effects` of an experiment: the config model, the camera presets and their parsing.

The stages that apply them to frames are ssa_sim.render.camera_effects (CameraEffects).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ssa_sim.config import StrictModel, parse_model
from ssa_sim.errors import InputError

PresetName = Literal["ideal", "uav_cmos", "analog_link"]


class CameraEffectsConfig(StrictModel):
    """`camera.effects` of an experiment: a preset and optional overrides (None = the preset's value)."""

    preset: PresetName = "ideal"
    # auto-exposure
    exposure_time_s: float | None = Field(None, ge=0.0, le=0.1, description="shutter time (motion blur), s")
    ae_target: float | None = Field(None, gt=0.0, lt=1.0, description="target mean luma (0..1, encoded)")
    ae_tau_s: float | None = Field(None, ge=0.0, le=10.0, description="exposure lag time constant, s")
    ae_max_gain: float | None = Field(None, ge=1.0, le=64.0, description="gain range [1/max, max] (linear)")
    ev_bias: float | None = Field(None, ge=-4.0, le=4.0, description="exposure compensation, stops")
    # tone
    flare: float | None = Field(None, ge=0.0, le=0.5, description="veiling glare: fraction of the mean light")
    highlight_knee: float | None = Field(
        None, ge=0.3, le=1.0, description="start of the soft shoulder (linear)"
    )
    saturation: float | None = Field(None, ge=0.0, le=2.0, description="1 = unchanged")
    contrast: float | None = Field(
        None,
        ge=0.5,
        le=2.0,
        description="tone-curve exponent on encoded values (> 1: darker mid-tones, white stays white)",
    )
    sharpen: float | None = Field(
        None, ge=0.0, le=3.0, description="unsharp-mask amount of the ISP (0 = off)"
    )
    # noise
    shot_noise_dn: float | None = Field(None, ge=0.0, le=40.0, description="shot noise std, 8-bit units")
    read_noise_dn: float | None = Field(None, ge=0.0, le=40.0, description="read noise std, 8-bit units")
    noise_grain_px: float | None = Field(
        None,
        ge=0.0,
        le=3.0,
        description="spatial correlation of the noise (demosaicing, denoising), Gaussian sigma in px",
    )
    noise_chroma: float | None = Field(
        None,
        ge=0.0,
        le=1.0,
        description="share of the noise variance that is per-channel (the rest is common to R, G, B)",
    )
    # lens
    distortion_k1: float | None = Field(None, ge=-0.5, le=0.5, description="radial k1 (< 0 barrel)")
    vignetting: float | None = Field(None, ge=0.0, lt=1.0, description="light lost in the corners (linear)")
    # white balance
    wb_warmth: float | None = Field(
        None, ge=-0.5, le=0.5, description="mean log-gain +R / -B of the auto white balance"
    )
    wb_drift: float | None = Field(None, ge=0.0, le=0.5, description="std of the R, B log-gains")
    wb_tau_s: float | None = Field(None, gt=0.0, le=600.0, description="correlation time of the drift, s")
    # link
    compression: Literal["none", "jpeg"] | None = None
    jpeg_quality: int | None = Field(None, ge=1, le=100)
    line_jitter_px: float | None = Field(None, ge=0.0, le=10.0, description="std of per-row shifts, px")
    chroma_smear_px: float | None = Field(None, ge=0.0, le=10.0, description="horizontal chroma blur, px")
    noise_band_rate: float | None = Field(None, ge=0.0, le=10.0, description="noise bands per frame (mean)")
    dropout_prob: float | None = Field(None, ge=0.0, le=1.0, description="chance of a dropout per frame")


_FIELDS = tuple(k for k in CameraEffectsConfig.model_fields if k != "preset")

_IDEAL = dict(
    exposure_time_s=0.0,
    ae_target=0.45,
    ae_tau_s=0.0,
    ae_max_gain=1.0,
    ev_bias=0.0,
    flare=0.0,
    highlight_knee=1.0,
    saturation=1.0,
    contrast=1.0,
    sharpen=0.0,
    wb_warmth=0.0,
    shot_noise_dn=0.0,
    read_noise_dn=0.0,
    noise_grain_px=0.0,
    noise_chroma=1.0,
    distortion_k1=0.0,
    vignetting=0.0,
    wb_drift=0.0,
    wb_tau_s=60.0,
    compression="none",
    jpeg_quality=100,
    line_jitter_px=0.0,
    chroma_smear_px=0.0,
    noise_band_rate=0.0,
    dropout_prob=0.0,
)

# The values of uav_cmos and analog_link were chosen on horizon_uav/train (see docs/rendering.md);
# horizon_uav/val was only used to check them.
PRESETS: dict[str, dict] = {
    "ideal": dict(_IDEAL),
    "uav_cmos": dict(
        _IDEAL,
        exposure_time_s=0.004,
        ae_target=0.85,
        ae_tau_s=0.25,
        ae_max_gain=8.0,
        flare=0.09,
        highlight_knee=0.6,
        saturation=1.3,
        contrast=2.0,
        sharpen=0.1,
        shot_noise_dn=4.0,
        read_noise_dn=2.0,
        noise_grain_px=0.0,
        noise_chroma=0.0,
        vignetting=0.55,
        wb_warmth=0.125,
        wb_drift=0.05,
        wb_tau_s=20.0,
        compression="jpeg",
        jpeg_quality=30,
    ),
    "analog_link": dict(
        _IDEAL,
        exposure_time_s=0.012,
        ae_target=0.8,
        ae_tau_s=0.4,
        ae_max_gain=8.0,
        flare=0.2,
        highlight_knee=0.45,
        saturation=1.3,
        contrast=1.8,
        sharpen=0.5,
        shot_noise_dn=6.0,
        read_noise_dn=5.0,
        noise_grain_px=0.8,
        noise_chroma=0.3,
        distortion_k1=-0.12,
        vignetting=0.5,
        wb_warmth=0.05,
        wb_drift=0.08,
        wb_tau_s=10.0,
        line_jitter_px=0.6,
        chroma_smear_px=2.5,
        noise_band_rate=0.3,
        dropout_prob=0.02,
    ),
}

PRESET_HELP = {
    "ideal": "the renderer's frames unchanged (the paper table's camera)",
    "uav_cmos": "a small digital camera: auto-exposure for the ground (sky near white), flare, punchy colour, noise, light sharpening, JPEG q30",
    "analog_link": "a 2010 FPV video link: barrel lens, strong noise, line jitter, chroma smear, bands, dropouts",
}


def resolve(cfg: CameraEffectsConfig) -> dict:
    """The effective parameter values: the preset's, with the config's non-None overrides."""
    vals = dict(PRESETS[cfg.preset])
    for k in _FIELDS:
        v = getattr(cfg, k)
        if v is not None:
            vals[k] = v
    return vals


def parse_effects(value, source: str = "camera.effects") -> CameraEffectsConfig:
    """A preset name (shorthand) or a mapping -> CameraEffectsConfig; bad values raise one InputError line."""
    if isinstance(value, CameraEffectsConfig):
        return value
    if isinstance(value, str):
        if value not in PRESETS:
            raise InputError(
                source, "preset", f"unknown camera preset {value!r} (choose from {', '.join(PRESETS)})"
            )
        return CameraEffectsConfig(preset=value)
    return parse_model(CameraEffectsConfig, value, source)
