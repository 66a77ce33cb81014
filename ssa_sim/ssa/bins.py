"""Summing obstacle (non-sky) pixels above the projected horizon in B bins (paper section 4.1, Fig. 6-7).

Two bin layouts:
- "body": vertical image columns of width W/B over the whole image width; a bin is a relative-yaw
  interval in the body frame. With the level horizon (no state, no camera tilt) this counts the
  obstacle pixels in the top half of the image, per column band: the fixed-wing camera of section 5.1.
- "earth": bins bounded by lines orthogonal to the horizon; a bin is a relative-yaw interval in a plane
  parallel to the ground. Every bin spans the same stretch of horizon, W/B px (16.0 px for W = 160,
  B = 10), so the spacing of the bin borders along the image x axis is
      dx = (W/B) / sqrt(1 + a^2) = (W/B) cos(phi),   a = tan(phi) = dy/dx,
  (Fig. 7: dy = a dx along the horizon and dx^2 + dy^2 = (W/B)^2). The 13.8 px of Fig. 7's second
  image is then the step at phi = acos(13.8 / 16) = 30.4 deg. The bins are centred (relative yaw 0) on
  the point where the orthogonal through the image centre meets the horizon; pixels whose position
  along the horizon falls outside the B bins (the image corners at large roll) are not counted.

Pixels belong to the bin that holds their centre. Per-pixel coordinates are precomputed once; a frame
then costs a few vectorised passes over the image (see `python -m ssa_sim bench ssa`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.render.camera import CameraModel
from ssa_sim.ssa.horizon import HorizonLine, clip_segment, project_horizon

BinMode = Literal["earth", "body"]


def paper_bin_step_x_px(width: int, n_bins: int, roll_rad: float) -> float:
    """Fig. 7's dx: x-spacing of bin borders that keeps W/B px of horizon per bin at image angle roll."""
    a = math.tan(roll_rad)
    return (width / n_bins) / math.sqrt(1.0 + a * a)


@dataclass(frozen=True)
class BinMeasurement:
    """One frame's bin sums (arrays of shape (B,), float64).

    counts: obstacle (non-sky) pixels above the horizon per bin (S_b); S_all = counts.sum().
    uncertainty: summed leaf uncertainty of all pixels (sky and non-sky) above the horizon per bin.
    obstacle_uncertainty: summed leaf uncertainty of the obstacle pixels per bin.
    pixels_above: number of pixels above the horizon per bin (the most S_b can be).
    top_elevation_rad: per bin, the highest elevation angle above the world horizontal among its obstacle
        pixels (the relative pitch theta_r to that bin's obstacle top); -inf for a bin without obstacle.
    horizon: the line used. mode: "earth" or "body" (earth falls back to body bins when the horizon is at
        infinity, camera looking straight up or down).
    bin_width_px: stretch of horizon (earth) or image width (body) per bin, W/B.
    bin_step_x_px: spacing of the bin borders along the image x axis (Fig. 7's dx).
    """

    counts: np.ndarray
    uncertainty: np.ndarray
    obstacle_uncertainty: np.ndarray
    pixels_above: np.ndarray
    top_elevation_rad: np.ndarray
    horizon: HorizonLine
    mode: str
    bin_width_px: float
    bin_step_x_px: float

    @property
    def s_all(self) -> float:
        return float(self.counts.sum())

    @property
    def theta_r_rad(self) -> float | None:
        """Elevation of the highest obstacle pixel above the horizon, None when there is none."""
        m = float(self.top_elevation_rad.max())
        return m if math.isfinite(m) else None


class HorizonBinner:
    """Bins the obstacle pixels of a sky mask above the horizon of a given attitude.

    camera: the onboard camera (intrinsics and tilt). n_bins: B. mode: "earth" or "body".
    """

    def __init__(self, camera: CameraModel, n_bins: int = 10, mode: BinMode = "earth"):
        if n_bins < 1:
            raise ValueError("n_bins must be >= 1")
        if mode not in ("earth", "body"):
            raise ValueError(f"unknown bin mode {mode!r} (earth, body)")
        self.camera = camera
        self.n_bins = int(n_bins)
        self.mode: BinMode = mode
        w, h = camera.width, camera.height
        self.shape = (h, w)
        self.bin_width_px = w / self.n_bins
        vv, uu = np.mgrid[0:h, 0:w]
        u = uu.ravel().astype(np.float64)
        v = vv.ravel().astype(np.float64)
        xn = (u - camera.cx) / camera.fx
        yn = (v - camera.cy) / camera.fy
        # float32 halves the memory traffic of the per-frame passes; 1e-7 relative is far below a pixel.
        self._u = u.astype(np.float32)
        self._v = v.astype(np.float32)
        self._xn = xn.astype(np.float32)
        self._yn = yn.astype(np.float32)
        self._inv_norm = (1.0 / np.sqrt(xn * xn + yn * yn + 1.0)).astype(np.float32)
        # Body bins: pixel u spans [u - 0.5, u + 0.5]; the image [-0.5, W - 0.5] is cut in B equal bands.
        self._body_bin = np.minimum(((u + 0.5) / self.bin_width_px).astype(np.int64), self.n_bins - 1)

    @classmethod
    def from_config(cls, camera: CameraModel, cfg) -> HorizonBinner:
        """From an `SsaConfig` (n_bins, bin_mode)."""
        return cls(camera, cfg.n_bins, cfg.bin_mode)

    def horizon(self, roll_rad: float, pitch_rad: float) -> HorizonLine:
        return project_horizon(self.camera, roll_rad, pitch_rad)

    def bin_step_x_px(self, horizon: HorizonLine) -> float:
        """Fig. 7's dx for this horizon (body bins: always W/B)."""
        if self.mode == "body" or horizon.at_infinity:
            return self.bin_width_px
        return self.bin_width_px * abs(float(horizon.tangent_px[0]))

    def _check(self, sky_mask: np.ndarray, uncertainty: np.ndarray | None) -> None:
        if not isinstance(sky_mask, np.ndarray) or sky_mask.shape != self.shape:
            got = getattr(sky_mask, "shape", type(sky_mask).__name__)
            raise InputError("sky_mask", None, f"expected a {self.shape} array, got {got}")
        if sky_mask.dtype != np.bool_:
            raise InputError(
                "sky_mask", None, f"expected a boolean mask (True = sky), got dtype {sky_mask.dtype}"
            )
        if uncertainty is not None and (
            not isinstance(uncertainty, np.ndarray) or uncertainty.shape != self.shape
        ):
            got = getattr(uncertainty, "shape", type(uncertainty).__name__)
            raise InputError("uncertainty", None, f"expected a {self.shape} array, got {got}")

    def _pixel_bins(self, horizon: HorizonLine, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Bin index of the pixels `idx` (flat indices) and a validity mask (None = all valid)."""
        if self.mode == "body" or horizon.at_infinity:
            return self._body_bin[idx], None
        tu, tv = float(horizon.tangent_px[0]), float(horizon.tangent_px[1])
        u0, v0 = float(horizon.foot_px[0]), float(horizon.foot_px[1])
        inv_w = 1.0 / self.bin_width_px
        # bin = floor(s / w + B/2), s = (p - foot) . t: position along the horizon from relative yaw 0.
        off = 0.5 * self.n_bins - (u0 * tu + v0 * tv) * inv_w
        f = self._u[idx] * np.float32(tu * inv_w) + self._v[idx] * np.float32(tv * inv_w)
        f += np.float32(off)
        valid = (f >= 0.0) & (f < self.n_bins)
        return f.astype(np.int64), valid  # truncation = floor for f >= 0; invalid ones are masked out

    def measure(
        self,
        sky_mask: np.ndarray,
        uncertainty: np.ndarray | None = None,
        roll_rad: float = 0.0,
        pitch_rad: float = 0.0,
    ) -> BinMeasurement:
        """Bin one segmented frame.

        sky_mask: (H, W) bool, True = sky. uncertainty: (H, W) leaf uncertainty (float) or None (zeros).
        roll_rad, pitch_rad: the attitude used for the horizon (estimated, or 0, 0 without state).
        """
        self._check(sky_mask, uncertainty)
        hz = self.horizon(roll_rad, pitch_rad)
        nb = self.n_bins
        if hz.at_infinity:
            idx = np.arange(sky_mask.size) if hz.sky_everywhere else np.zeros(0, dtype=np.int64)
            sin_e = None
        else:
            n0, n1, n2 = (np.float32(x) for x in hz.up_cam)
            d = self._xn * n0
            d += self._yn * n1
            d += n2  # d = n . K^-1 [u v 1], > 0 above the horizon
            idx = np.flatnonzero(d > 0.0)
            sin_e = d[idx]
        bins, valid = self._pixel_bins(hz, idx)
        obstacle = ~sky_mask.ravel()[idx]
        if valid is not None:
            bins, obstacle, idx = bins[valid], obstacle[valid], idx[valid]
            if sin_e is not None:
                sin_e = sin_e[valid]
        pixels_above = np.bincount(bins, minlength=nb).astype(np.float64)
        counts = np.bincount(bins, weights=obstacle, minlength=nb)
        if uncertainty is not None:
            unc = uncertainty.ravel()[idx].astype(np.float64)
            unc_bins = np.bincount(bins, weights=unc, minlength=nb)
            obs_unc = np.bincount(bins[obstacle], weights=unc[obstacle], minlength=nb)
        else:
            unc_bins = np.zeros(nb)
            obs_unc = np.zeros(nb)
        top = np.full(nb, -np.inf)
        if obstacle.any():
            ob_bins = bins[obstacle]
            if sin_e is None:  # horizon at infinity, camera looking straight up: everything is "above"
                s = (self._inv_norm[idx[obstacle]] * np.float32(math.copysign(1.0, hz.up_cam[2]))).astype(
                    np.float64
                )
            else:
                s = (sin_e[obstacle] * self._inv_norm[idx[obstacle]]).astype(np.float64)
            np.maximum.at(top, ob_bins, s)
            ok = np.isfinite(top)
            top[ok] = np.arcsin(np.clip(top[ok], -1.0, 1.0))
        return BinMeasurement(
            counts=counts,
            uncertainty=unc_bins,
            obstacle_uncertainty=obs_unc,
            pixels_above=pixels_above,
            top_elevation_rad=top,
            horizon=hz,
            mode="body" if (self.mode == "body" or hz.at_infinity) else "earth",
            bin_width_px=self.bin_width_px,
            bin_step_x_px=self.bin_step_x_px(hz),
        )

    def capacity(self, roll_rad: float = 0.0, pitch_rad: float = 0.0) -> np.ndarray:
        """(B,) pixels above the horizon per bin at this attitude (the largest value each S_b can take)."""
        empty = np.ones(self.shape, dtype=bool)
        return self.measure(empty, None, roll_rad, pitch_rad).pixels_above

    def bin_borders(self, horizon: HorizonLine) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The B+1 bin borders above the horizon as image segments (for drawing, e.g. the onboard video);
        borders outside the image are left out."""
        w, h = self.camera.width, self.camera.height
        out = []
        if horizon.at_infinity:
            return out
        for k in range(self.n_bins + 1):
            if self.mode == "body":
                u = -0.5 + k * self.bin_width_px
                top, bottom = np.array([u, -0.5]), np.array([u, min(h - 0.5, max(-0.5, horizon.v_at(u)))])
                # the part of the column above the horizon: from the top edge (or bottom) to the line
                if horizon.normal_px[1] > 0:  # upside-down: sky is below the line
                    top, bottom = np.array([u, h - 0.5]), bottom
                seg = clip_segment(top, bottom, w, h)
            else:
                s = (k - 0.5 * self.n_bins) * self.bin_width_px
                p = horizon.foot_px + s * horizon.tangent_px
                seg = clip_segment(p, p + 4.0 * (w + h) * horizon.normal_px, w, h)
            if seg is not None:
                out.append(seg)
        return out
