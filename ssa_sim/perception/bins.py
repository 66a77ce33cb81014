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
  the point where the orthogonal through the image centre meets the horizon (phi is the angle of the
  projected line in the image: the roll for an untilted camera); pixels whose position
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
from ssa_sim.perception.config import default_centre_bins
from ssa_sim.perception.horizon import HorizonLine, clip_segment, project_horizon
from ssa_sim.render.camera import CameraModel

BinMode = Literal["earth", "body"]


def paper_bin_step_x_px(width: int, n_bins: int, roll_rad: float) -> float:
    """Fig. 7's dx: x-spacing of bin borders that keeps W/B px of horizon per bin at image angle roll."""
    a = math.tan(roll_rad)
    return (width / n_bins) / math.sqrt(1.0 + a * a)


@dataclass(frozen=True)
class BinMeasurement:
    """One frame's bin sums (arrays of shape (B,), float64).

    counts: obstacle (non-sky) pixels above the horizon per bin (S_b); S_all = counts.sum().
    obstacle_uncertainty: summed leaf uncertainty of the obstacle pixels per bin.
    uncertainty_sum: summed leaf uncertainty of all pixels (sky and non-sky) above the horizon (the
        paper's "uncertainty of all classifications"), over the whole image width.
    theta_r_rad / theta_r_centre_rad: the highest elevation angle above the horizon (relative pitch
        theta_r) among the binned obstacle pixels / those in the centre bins; None when there is none.
    centre_bins: the centre bins used for theta_r_centre_rad.
    horizon: the line used. mode: "earth" or "body" (earth falls back to body bins when the horizon is at
        infinity, camera looking straight up or down).
    bin_width_px: stretch of horizon (earth) or image width (body) per bin, W/B.
    bin_step_x_px: spacing of the bin borders along the image x axis (Fig. 7's dx).
    """

    counts: np.ndarray
    obstacle_uncertainty: np.ndarray
    uncertainty_sum: float
    theta_r_rad: float | None
    theta_r_centre_rad: float | None
    centre_bins: tuple[int, ...]
    horizon: HorizonLine
    mode: str
    bin_width_px: float
    bin_step_x_px: float

    @property
    def s_all(self) -> float:
        return float(self.counts.sum())


class HorizonBinner:
    """Bins the obstacle pixels of a sky mask above the horizon of a given attitude.

    camera: the onboard camera (intrinsics and tilt). n_bins: B. mode: "earth" or "body".
    centre_bins: the bins around the flight direction (for theta_r_centre_rad); default: the two (even B)
        or three (odd B) middle bins.
    horizon_band_rad: only pixels rising more than this above the horizon count (0: the paper).

    Per frame: one pass gives n . K^-1 [u v 1] for every pixel (its sign is above/below the horizon, its
    value times a precomputed 1/|K^-1 [u v 1]| the sine of the elevation); only the obstacle pixels above
    the horizon are then binned, into slots 0..B+1 where slots 0 and B+1 collect the pixels outside the
    B bins (earth mode at large roll) and are dropped.
    """

    def __init__(
        self,
        camera: CameraModel,
        n_bins: int = 10,
        mode: BinMode = "earth",
        centre_bins: tuple[int, ...] | None = None,
        horizon_band_rad: float = 0.0,
    ):
        if n_bins < 1:
            raise ValueError("n_bins must be >= 1")
        if mode not in ("earth", "body"):
            raise ValueError(f"unknown bin mode {mode!r} (earth, body)")
        self.camera = camera
        self.n_bins = int(n_bins)
        self.mode: BinMode = mode
        self.centre_bins = tuple(centre_bins) if centre_bins is not None else default_centre_bins(self.n_bins)
        if not self.centre_bins or any(not 0 <= c < self.n_bins for c in self.centre_bins):
            raise ValueError(
                f"centre_bins {self.centre_bins} must be non-empty and within 0..{self.n_bins - 1}"
            )
        w, h = camera.width, camera.height
        self.shape = (h, w)
        self.bin_width_px = w / self.n_bins
        vv, uu = np.mgrid[0:h, 0:w]
        u = uu.ravel().astype(np.float64)
        v = vv.ravel().astype(np.float64)
        xn = (u - camera.cx) / camera.fx
        yn = (v - camera.cy) / camera.fy
        # float32 halves the memory traffic of the per-frame pass; 1e-7 relative is far below a pixel.
        self._inv_norm = (1.0 / np.sqrt(xn * xn + yn * yn + 1.0)).astype(np.float32)
        self._p = np.stack([xn, yn, np.ones_like(xn)]).astype(np.float32)  # (3, H*W)
        self._check_band(horizon_band_rad)
        self.horizon_band_rad = float(horizon_band_rad)  # the band when measure() is given none
        # Body bins: pixel u spans [u - 0.5, u + 0.5]; the image [-0.5, W - 0.5] is cut in B equal bands.
        body_bin = np.minimum(((u + 0.5) / self.bin_width_px).astype(np.int64), self.n_bins - 1)
        self._body_slot = body_bin + 1
        self._slot_ok = np.zeros(self.n_bins + 2, bool)
        self._slot_ok[1 : self.n_bins + 1] = True
        self._slot_centre = np.zeros(self.n_bins + 2, bool)
        self._slot_centre[np.array(self.centre_bins) + 1] = True

    @classmethod
    def from_config(cls, camera: CameraModel, cfg) -> HorizonBinner:
        """From a `PerceptionConfig` (n_bins, bin_mode, centre_bins, horizon_band_deg)."""
        return cls(camera, cfg.n_bins, cfg.bin_mode, cfg.centre_bins_resolved, cfg.horizon_band_rad)

    @staticmethod
    def _check_band(band_rad: float) -> None:
        if not 0.0 <= band_rad < 0.5 * math.pi:
            raise ValueError(f"horizon band must be in [0, pi/2) rad, got {band_rad}")

    def _above(self, d: np.ndarray, at_infinity: bool, band_rad: float) -> np.ndarray:
        """Pixels above the horizon band: elevation e > band, i.e. d = n . r > sin(band) |r| (at infinity d
        is sin(e) itself). A zero band is the paper's d > 0, kept as that very comparison."""
        if band_rad == 0.0:
            return d > 0.0
        sin_b = np.float32(math.sin(band_rad))
        return d > (sin_b if at_infinity else sin_b / self._inv_norm)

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

    def _coefficients(self, hz: HorizonLine) -> np.ndarray:
        """(2, 3) float32 rows giving, for P = [xn, yn, 1] per pixel: row 0 . P = n . K^-1 [u v 1]
        (> 0 above the horizon), row 1 . P = the earth-mode slot coordinate f (slot = floor(f), clipped to
        0..B+1; f = s / w + B/2 + 1 with s = (p - foot) . t the position along the horizon)."""
        n0, n1, n2 = (float(x) for x in hz.up_cam)
        coef = np.zeros((2, 3))
        coef[0] = (n0, n1, n2)
        if self.mode == "earth":
            cam = self.camera
            inv_w = 1.0 / self.bin_width_px
            tu, tv = float(hz.tangent_px[0]) * inv_w, float(hz.tangent_px[1]) * inv_w
            u0, v0 = float(hz.foot_px[0]), float(hz.foot_px[1])
            # u = fx xn + cx, v = fy yn + cy: f is affine in (xn, yn) as well
            coef[1] = (
                cam.fx * tu,
                cam.fy * tv,
                (cam.cx - u0) * tu + (cam.cy - v0) * tv + 0.5 * self.n_bins + 1.0,
            )
        return coef.astype(np.float32)

    def measure(
        self,
        sky_mask: np.ndarray,
        uncertainty: np.ndarray | None = None,
        roll_rad: float = 0.0,
        pitch_rad: float = 0.0,
        band_rad: float | None = None,
    ) -> BinMeasurement:
        """Bin one segmented frame.

        sky_mask: (H, W) bool, True = sky. uncertainty: (H, W) leaf uncertainty (float) or None (zeros).
        roll_rad, pitch_rad: the attitude used for the horizon (estimated, or 0, 0 without state).
        band_rad: pixels rising less than this above the horizon count neither as obstacle nor as above
            it (None: the binner's horizon_band_rad).
        """
        self._check(sky_mask, uncertainty)
        band = self.horizon_band_rad if band_rad is None else float(band_rad)
        self._check_band(band)
        hz = self.horizon(roll_rad, pitch_rad)
        nb = self.n_bins
        if hz.at_infinity:  # looking straight up (all above) or down (nothing above)
            d = self._inv_norm if hz.sky_everywhere else -self._inv_norm
            f = None
        elif self.mode == "earth":
            d, f = self._coefficients(hz) @ self._p  # one pass over the image for both
        else:
            d, f = self._coefficients(hz)[0] @ self._p, None
        above = self._above(d, hz.at_infinity, band)
        obstacle_above = np.greater(above, sky_mask.ravel())  # above & ~sky in one pass (bools: 1 > 0)
        idx = np.flatnonzero(obstacle_above)
        if f is None:
            slot = self._body_slot[idx]
        else:
            fi = f[idx]
            np.clip(fi, 0.0, nb + 1.0, out=fi)  # non-negative, so truncation is floor
            slot = fi.astype(np.int64)
        counts = np.bincount(slot, minlength=nb + 2)[1 : nb + 1].astype(np.float64)
        if uncertainty is not None:
            unc = uncertainty.ravel()
            obs_unc = np.bincount(slot, weights=unc[idx], minlength=nb + 2)[1 : nb + 1]
            unc_sum = float(np.dot(unc, above.astype(unc.dtype)))
        else:
            obs_unc = np.zeros(nb)
            unc_sum = 0.0
        theta_r = theta_r_c = None
        if idx.size:
            ok = self._slot_ok[slot]
            if ok.any():
                # elevation of a pixel ray: sin(e) = n . r / |r| = d * inv_norm
                # (at infinity d is already +-inv_norm: looking up, e = 90 deg - angle off the axis)
                s = d[idx] if hz.at_infinity else d[idx] * self._inv_norm[idx]
                theta_r = math.asin(min(1.0, float(s[ok].max())))
                cen = self._slot_centre[slot]
                if cen.any():
                    theta_r_c = math.asin(min(1.0, float(s[cen].max())))
        return BinMeasurement(
            counts=counts,
            obstacle_uncertainty=obs_unc,
            uncertainty_sum=unc_sum,
            theta_r_rad=theta_r,
            theta_r_centre_rad=theta_r_c,
            centre_bins=self.centre_bins,
            horizon=hz,
            mode="body" if (self.mode == "body" or hz.at_infinity) else "earth",
            bin_width_px=self.bin_width_px,
            bin_step_x_px=self.bin_step_x_px(hz),
        )

    def flat_world_sky(self, roll_rad: float, pitch_rad: float) -> np.ndarray:
        """(H, W) bool sky mask of a flat, open world at this attitude: sky exactly above its horizon."""
        hz = self.horizon(roll_rad, pitch_rad)
        if hz.at_infinity:
            return np.full(self.shape, hz.sky_everywhere)
        return (self._coefficients(hz)[0] @ self._p > 0.0).reshape(self.shape)

    def capacity(self, roll_rad: float = 0.0, pitch_rad: float = 0.0) -> np.ndarray:
        """(B,) pixels above the horizon per bin at this attitude (the largest value each S_b can take)."""
        return self.measure(np.zeros(self.shape, dtype=bool), None, roll_rad, pitch_rad).counts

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
