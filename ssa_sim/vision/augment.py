"""Seeded augmentations of labelled training images for a flying camera.

The photographs of the training sets are taken at eye level, with a level horizon, under street light.
A small aircraft banks (the horizon rolls), its auto-exposure swings with the sky fraction, and it sees
haze over distance. Each function is pure: it takes arrays (and a generator where random) and returns new
arrays; the inputs are not modified.

Images are (H, W, 3) uint8 RGB, masks (H, W) uint8 with 255 sky / 0 not sky / 128 ignore.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ssa_sim.vision.datasets import IGNORE, LabelledImage

# Haze colour: a bright grey-blue (sRGB), the colour of a hazy horizon sky.
HAZE_RGB = (200, 210, 225)
_GAMMA = 2.2  # the sRGB curve, approximated by a power law, for exposure changes in linear light


def rotate(rgb: np.ndarray, mask: np.ndarray, roll_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """Rotate image and mask by `roll_rad` about the image centre (positive = counter-clockwise on screen,
    the view of a camera rolled clockwise), keeping the size.

    The image is resampled bilinearly with reflect-101 borders (so that patch features next to the border
    see plausible content); the mask with nearest neighbour, and every pixel whose source lies outside the
    original image is marked 128 (ignore), so the invented border is never trained on.
    """
    h, w = mask.shape
    centre = ((w - 1) / 2.0, (h - 1) / 2.0)
    m = cv2.getRotationMatrix2D(centre, math.degrees(roll_rad), 1.0)
    out = cv2.warpAffine(rgb, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT_101)
    out_mask = cv2.warpAffine(
        mask, m, (w, h), flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=IGNORE
    )
    # Pixels whose bilinear footprint reaches outside the source are ignored too: warp a validity image.
    inside = cv2.warpAffine(
        np.full((h, w), 255, np.uint8),
        m,
        (w, h),
        flags=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_CONSTANT,
        borderValue=0,
    )
    out_mask[inside < 255] = IGNORE
    return out, out_mask


def exposure(rgb: np.ndarray, ev: float) -> np.ndarray:
    """Change the exposure by `ev` stops: linear light (gamma 2.2) times 2**ev, clipped, re-encoded."""
    lin = (rgb.astype(np.float32) / 255.0) ** _GAMMA
    out = np.clip(lin * np.float32(2.0**ev), 0.0, 1.0) ** (1.0 / _GAMMA)
    return np.round(out * 255.0).astype(np.uint8)


def haze(rgb: np.ndarray, strength: float, falloff: float = 0.7, colour=HAZE_RGB) -> np.ndarray:
    """Blend towards a bright grey-blue with a depth-free vertical ramp.

    alpha(row) = strength * (1 - falloff * row / (H - 1)): the top of the image (far away, or sky) is hazed
    most, the bottom (near ground) least. strength in [0, 1]; falloff in [0, 1].
    """
    h = rgb.shape[0]
    ramp = 1.0 - falloff * np.arange(h, dtype=np.float32) / max(h - 1, 1)
    alpha = (np.float32(strength) * ramp)[:, None, None]
    out = (1.0 - alpha) * rgb.astype(np.float32) + alpha * np.asarray(colour, np.float32)
    return np.clip(np.round(out), 0, 255).astype(np.uint8)


def white_balance(rgb: np.ndarray, gains: tuple[float, float, float]) -> np.ndarray:
    """Per-channel gains (R, G, B) in linear light, as a camera's white balance would apply them."""
    lin = (rgb.astype(np.float32) / 255.0) ** _GAMMA
    out = np.clip(lin * np.asarray(gains, np.float32), 0.0, 1.0) ** (1.0 / _GAMMA)
    return np.round(out * 255.0).astype(np.uint8)


@dataclass(frozen=True)
class AugmentParams:
    """Ranges of the random augmentation. Each draw is uniform in its range; 0 disables a change.

    max_roll_rad: roll angle drawn in [-max, max]. max_ev: exposure in [-max, max] stops.
    max_haze: haze strength in [0, max]. max_wb: log2 of each channel gain in [-max, max].
    p_*: probability of applying each change.
    """

    max_roll_rad: float = math.radians(45.0)
    max_ev: float = 1.0
    max_haze: float = 0.5
    max_wb: float = 0.15
    p_roll: float = 0.5
    p_exposure: float = 0.5
    p_haze: float = 0.3
    p_wb: float = 0.3


def augment(
    sample: LabelledImage, rng: np.random.Generator, params: AugmentParams | None = None
) -> LabelledImage:
    """One random augmented copy of `sample` (photometric changes first, then the roll).

    The same generator state gives the same copy: a fixed number of draws is taken whatever is applied.
    """
    p = params or AugmentParams()
    u = rng.random(4)
    roll = rng.uniform(-p.max_roll_rad, p.max_roll_rad)
    ev = rng.uniform(-p.max_ev, p.max_ev)
    hz = rng.uniform(0.0, p.max_haze)
    wb = 2.0 ** rng.uniform(-p.max_wb, p.max_wb, size=3)
    rgb, mask = sample.rgb, sample.mask
    if u[3] < p.p_wb and p.max_wb > 0:
        rgb = white_balance(rgb, tuple(wb))
    if u[1] < p.p_exposure and p.max_ev > 0:
        rgb = exposure(rgb, ev)
    if u[2] < p.p_haze and p.max_haze > 0:
        rgb = haze(rgb, hz)
    if u[0] < p.p_roll and p.max_roll_rad > 0:
        rgb, mask = rotate(rgb, mask, roll)
    return LabelledImage(f"{sample.name}@aug", rgb, mask, sample.source)


def augment_set(
    samples: list[LabelledImage], copies: int, rng: np.random.Generator, params: AugmentParams | None = None
) -> list[LabelledImage]:
    """The originals followed by `copies` augmented copies of each (in order: all first copies, ...)."""
    out = list(samples)
    for k in range(copies):
        for s in samples:
            a = augment(s, rng, params)
            out.append(LabelledImage(f"{s.name}@aug{k}", a.rgb, a.mask, s.source))
    return out
