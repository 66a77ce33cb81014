"""The per-frame compositing of sky, clouds, sun and haze for a sky preset (numpy, 19200 pixels).

The presets are ssa_sim.render.sky_presets, re-exported here for callers outside this package.

Everything that does not depend on the pose is precomputed when a preset is set up:
- a 2-D look-up table of the clear-sky colour over (elevation, angle to the sun): brighter and less
  saturated towards the horizon, a sun disc and a forward-scattering glow (Mie-like, strongest low);
- a seeded, tiling cloud texture on a flat layer at `cloud_height_m` (alpha + colour per texel);
- the fog colour (the horizon colour seen in the pixel's direction to the sun).
Per frame only cheap gathers and blends remain: view directions (one 3x4 matmul), two LUT indices, a
cloud-texture gather by the ray's intersection with the cloud layer, and exponential haze from range.
Clouds are sky in the mask; haze tints geometry only (the mask comes from depth, not colour).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ssa_sim.render.sky_presets import SkyPreset
from ssa_sim.rng import child_rng

N_ELEV = 256  # LUT rows: dz = sin(elevation) from -1 to 1
N_SUN = 512  # LUT columns: sin(angle to sun / 2) from 0 to 1 (fine near the sun, where it matters)
CLOUD_TEX = 256  # power of two: wrap by bit-mask; small, so that random gathers stay in cache
CLOUD_SIGMAS = (0.0, 1.5, 4.0, 12.0, math.inf)  # blur (texels) of each cloud texture level
SKY_TEX = 256  # fine-texture tile (texels), sampled by the stereographic direction of the ray
SKY_TEX_PER_UNIT = 100.0  # texels per stereographic unit: ~1 texel per pixel at the horizon (90 deg camera)
SKY_TEX_BASE = 8  # coarsest octave: 8 cycles per tile (~32 px), finest: 1 cycle per 2 texels
SKY_TEX_PERSISTENCE = 0.5  # amplitude ratio between octaves (0.5: smooth; 1: white)


def _fbm_tiling(
    rng: np.random.Generator,
    size: int,
    octaves: int = 6,
    base: int = 4,
    persistence: float = 0.55,
    normal: bool = False,
) -> np.ndarray:
    """Tiling fBm (size x size float32): octaves of base, 2 base, ... cycles per tile (at most size),
    each a wrap-padded random grid (uniform, or standard normal) upsampled bicubically, amplitudes
    falling by `persistence`."""
    acc = np.zeros((size, size), np.float32)
    amp = 1.0
    for k in range(octaves):
        n = base << k
        if n > size:
            break
        grid = rng.standard_normal((n, n)) if normal else rng.random((n, n))
        g = np.pad(grid.astype(np.float32), 2, mode="wrap")
        cell = size // n
        up = cv2.resize(g, ((n + 4) * cell, (n + 4) * cell), interpolation=cv2.INTER_CUBIC)
        acc += amp * up[2 * cell : 2 * cell + size, 2 * cell : 2 * cell + size]
        amp *= persistence
    return acc


def _sky_texture(rng: np.random.Generator, patches: float = 1.0) -> np.ndarray:
    """Zero-mean, unit-std tiling fBm (SKY_TEX x SKY_TEX float32) from SKY_TEX_BASE cycles per tile down to
    two texels per cycle, octave amplitudes falling by SKY_TEX_PERSISTENCE; with patches < 1, zero outside
    that fraction of the tile (a coarse fBm thresholded by rank, soft edges; unit std inside)."""
    finest = SKY_TEX // 2  # octaves up to two texels per cycle
    octaves = (finest // SKY_TEX_BASE).bit_length()
    acc = _fbm_tiling(rng, SKY_TEX, octaves, SKY_TEX_BASE, SKY_TEX_PERSISTENCE, normal=True)
    acc -= acc.mean()
    acc /= max(float(acc.std()), 1e-6)
    if patches < 1.0:
        coarse = _fbm_tiling(rng, SKY_TEX, 3, 2, 0.5, normal=True)  # 2, 4, 8 cycles per tile
        rank = np.empty(coarse.size, np.float32)
        rank[np.argsort(coarse, axis=None)] = np.linspace(0, 1, coarse.size, dtype=np.float32)
        acc *= np.clip((rank.reshape(acc.shape) - (1.0 - patches)) / 0.1, 0.0, 1.0)
    return acc


def _blur_wrap(img: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian blur of a tiling texture (wrap-padded, since OpenCV's blur has no wrap border)."""
    p = int(3 * sigma) + 1
    pad = np.pad(img, ((p, p), (p, p)) + ((0, 0),) * (img.ndim - 2), mode="wrap")
    return cv2.GaussianBlur(pad, (0, 0), sigma)[p:-p, p:-p]


class SkyModel:
    """Precomputed tables of one preset; `composite(...)` does the per-frame work."""

    def __init__(self, preset: SkyPreset, seed: int, camera) -> None:
        self.preset = p = preset
        self.seed = seed
        self.sun = p.sun_dir_enu.astype(np.float32)
        self._lut = self._sky_lut(p).reshape(-1, 3)
        lut4 = np.concatenate([self._lut, np.ones((len(self._lut), 1), np.float32)], axis=1)
        self._lut_rgba = (lut4 * 255 + 0.5).astype(np.uint8).view(np.uint32).reshape(-1)
        self._horizon_row = int(round((0.0 + 1.0) * 0.5 * (N_ELEV - 1)))
        # cloud layer: equalised fBm so that `cloud_cover` is the covered fraction
        rng = child_rng(seed, f"render.sky.clouds.{p.name}")
        n = _fbm_tiling(rng, CLOUD_TEX, octaves=5)
        rank = np.empty(n.size, np.float32)
        rank[np.argsort(n, axis=None)] = np.linspace(0, 1, n.size, dtype=np.float32)
        rank = rank.reshape(n.shape)
        thr = 1.0 - p.cloud_cover
        alpha = (
            np.clip((rank - thr) / max(p.cloud_soft, 1e-3), 0, 1)
            if p.cloud_cover > 0
            else np.zeros_like(rank)
        )
        core = np.clip((rank - thr) / max(p.cloud_cover, 1e-3), 0, 1) ** 0.8
        cb, cd = np.asarray(p.cloud_bright, np.float32), np.asarray(p.cloud_dark, np.float32)
        ccol = cb[None, None] * (1 - core[..., None]) + cd[None, None] * core[..., None]
        # light fine texture inside clouds, as in photographs
        fine = _fbm_tiling(child_rng(seed, f"render.sky.cloudfine.{p.name}"), CLOUD_TEX, 4, 32)
        fine = (fine - fine.mean()) / max(float(fine.std()), 1e-6)
        ccol *= (1.0 + 0.02 * fine)[..., None]
        # Pre-blurred levels (a poor man's mipmap): near the horizon one pixel spans many texels and
        # point-sampling the sharp texture would give salt-and-pepper clouds. The last level is the
        # mean (the foreshortened cloud band at the horizon averages out).
        ccol = np.clip(ccol, 0, 1)
        alphas, cols = [], []
        for sigma in CLOUD_SIGMAS:
            if sigma == 0.0:
                al, co = alpha, ccol
            elif math.isinf(sigma):
                al, co = (
                    np.full_like(alpha, alpha.mean()),
                    np.broadcast_to(ccol.mean(axis=(0, 1)), ccol.shape),
                )
            else:
                al, co = (
                    _blur_wrap(alpha.astype(np.float32), sigma),
                    _blur_wrap(ccol.astype(np.float32), sigma),
                )
            alphas.append(al.reshape(-1))
            cols.append(co.reshape(-1, 3))
        # packed RGBA (alpha = coverage) in one uint32 per texel: one gather per pixel
        rgba = np.concatenate([np.concatenate(cols), np.concatenate(alphas)[:, None]], axis=1)
        self._cloud_rgba = (np.clip(rgba, 0, 1) * 255 + 0.5).astype(np.uint8).view(np.uint32).reshape(-1)
        self.has_clouds = p.cloud_cover > 0
        # clouds fade out towards the horizon (foreshortened, behind haze); table over the LUT rows
        dz = np.linspace(-1, 1, N_ELEV, dtype=np.float32)
        self._cloud_fade_255 = (np.clip((dz - p.cloud_fade_start) / p.cloud_fade_width, 0, 1) / 255.0).astype(
            np.float32
        )
        # blur level by elevation: a pixel's footprint on the layer grows ~ H / dz^2 (radially)
        texel_m = p.cloud_scale_m / CLOUD_TEX
        pix_rad = camera.hfov_rad / camera.width
        need = (p.cloud_height_m / np.maximum(dz, 0.02) ** 2) * pix_rad / texel_m / 2.5
        level = np.searchsorted(np.asarray(CLOUD_SIGMAS), need)
        level = np.minimum(level, len(CLOUD_SIGMAS) - 1)
        self._cloud_level = (level * CLOUD_TEX * CLOUD_TEX).astype(np.int32)  # offset into the stack
        self._haze_k = np.float32(3.0 / p.visibility_m)
        # fine sky texture: unit-std fBm (flat) and the amplitude over the LUT rows (fades in above the horizon)
        self._tex = None
        if p.texture > 0.0 or p.texture_cloud > 0.0:
            self._tex = _sky_texture(
                child_rng(seed, f"render.sky.texture.{p.name}"), p.texture_patches
            ).reshape(-1)
            ramp = np.clip(dz / max(p.texture_fade, 1e-3), 0.0, 1.0).astype(np.float32)
            self._tex_amp = (p.texture * ramp).astype(np.float32)
            self._tex_amp_cloud = (p.texture_cloud * ramp).astype(np.float32)
        # static per-pixel factors
        rays = camera.pixel_rays.reshape(-1, 3).astype(np.float32)
        self._rays = rays
        self._inv_rayz_k = (-self._haze_k / rays[:, 2]).astype(np.float32)  # range = z-depth / ray z
        self._inv_rayz = (1.0 / rays[:, 2]).astype(np.float32)
        u = (np.arange(camera.width) - camera.cx) / (camera.width / 2)
        v = (np.arange(camera.height) - camera.cy) / (camera.width / 2)
        r2 = (u[None, :] ** 2 + v[:, None] ** 2).reshape(-1)
        self._vignette = (1.0 - p.vignette * r2 / r2.max()).astype(np.float32)

    @staticmethod
    def _sky_lut(p: SkyPreset) -> np.ndarray:
        dz = np.linspace(-1, 1, N_ELEV)[:, None]
        s = np.linspace(0, 1, N_SUN)[None, :]  # sin(angle / 2)
        ang = 2 * np.arcsin(s)
        cs = np.cos(ang)
        zen, hor = np.asarray(p.zenith), np.asarray(p.horizon)
        t = (1 - np.clip(dz, 0, 1)) ** p.horizon_power
        base = zen[None, None] * (1 - t[..., None]) + hor[None, None] * t[..., None]
        below = np.clip(-dz * 6, 0, 1)[..., None]
        base = base * (1 - 0.12 * below)
        glow = np.asarray(p.glow)[None, None]
        g = p.glow_near * np.exp((cs - 1) / 0.006) + p.glow_wide * np.exp((cs - 1) / 0.3) * (0.4 + 0.6 * t)
        col = base + glow * g[..., None]
        if p.sun_disc_deg > 0:
            disc = np.clip((math.radians(p.sun_disc_deg) - ang) / math.radians(0.4), 0, 1)
            disc = np.broadcast_to(disc, cs.shape)[..., None]
            col = col * (1 - disc) + np.array([1.0, 0.99, 0.96]) * disc
        return np.clip(col, 0, 1).astype(np.float32)

    def composite(
        self, rgb: np.ndarray, depth: np.ndarray, r_world_from_cam: np.ndarray, cam_pos: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(rgb uint8 HxWx3 with sky and haze, sky mask HxW bool) from the raw FLAT render and its depth.

        One blend does it all: out = vignette * (rgb * (1 - f) + bg * f), where bg is the sky colour
        (with clouds) for sky pixels and the horizon colour in the pixel's direction for geometry, and
        f is the haze fraction from range for geometry and 1 for sky.
        """
        h, w = depth.shape
        m = np.empty((3, 4), np.float32)
        m[:, :3] = r_world_from_cam.T
        m[:, 3] = r_world_from_cam.T @ self.sun
        d4 = self._rays @ m  # (N, 4): world direction x, y, z and cos(angle to the sun)
        dz = d4[:, 2]
        flat_depth = depth.reshape(-1)
        hit = flat_depth > 0.0
        ie = ((dz + 1.0) * (0.5 * (N_ELEV - 1)) + 0.5).astype(np.intp)
        ia = (np.sqrt(np.clip(1.0 - d4[:, 3], 0.0, 2.0) * 0.5) * (N_SUN - 1) + 0.5).astype(np.intp)
        row = np.where(hit, self._horizon_row, ie)
        # gathered as packed RGBA; cvtColor drops alpha much faster than a strided numpy copy
        bg = cv2.cvtColor(
            np.take(self._lut_rgba, row * N_SUN + ia).view(np.uint8).reshape(h, w, 4), cv2.COLOR_RGBA2RGB
        )
        # clouds and texture only on the band of rows that contains sky (often half the image)
        need_rows = self.has_clouds or self._tex is not None
        sky_rows = np.flatnonzero(~hit.reshape(h, w).all(axis=1)) if need_rows else ()
        a = None  # the cloud cover of the band, when there are clouds
        if self.has_clouds and len(sky_rows):
            r0, r1 = int(sky_rows[0]), int(sky_rows[-1]) + 1
            sl = slice(r0 * w, r1 * w)
            d, iel = d4[sl], ie[sl]
            k = (self.preset.cloud_height_m - float(cam_pos[2])) / np.maximum(d[:, 2], 0.02)
            scale = CLOUD_TEX / self.preset.cloud_scale_m
            cu = ((d[:, 0] * k + float(cam_pos[0])) * scale).astype(np.int32) & (CLOUD_TEX - 1)
            cv = ((d[:, 1] * k + float(cam_pos[1])) * scale).astype(np.int32) & (CLOUD_TEX - 1)
            ci = cv * CLOUD_TEX + cu + np.take(self._cloud_level, iel)
            cl = np.take(self._cloud_rgba, ci).view(np.uint8).reshape(r1 - r0, w, 4)
            a = cl[:, :, 3] * np.take(self._cloud_fade_255, iel).reshape(r1 - r0, w)
            a[hit[sl].reshape(r1 - r0, w)] = 0.0
            bg[r0:r1] = cv2.blendLinear(bg[r0:r1], cv2.cvtColor(cl, cv2.COLOR_RGBA2RGB), 1.0 - a, a)
        if self._tex is not None and len(sky_rows):
            self._texture(bg, d4, ie, hit, w, sky_rows, a)
        # aerial perspective: haze fraction from the range along the ray (z-depth / ray z)
        if self.preset.haze_scale_height_m > 0.0:
            f = self._layered_haze(flat_depth, dz, float(cam_pos[2]))
        else:
            f = 1.0 - np.exp(flat_depth * self._inv_rayz_k)
        f[~hit] = 1.0
        w2 = f * self._vignette
        w1 = self._vignette - w2
        out = cv2.blendLinear(rgb, bg, w1.reshape(h, w), w2.reshape(h, w))
        if self.preset.glare > 0.0 or self.preset.veil > 0.0:
            out = self._bloom(out, d4[:, 3], float(r_world_from_cam[:, 2] @ self.sun))
        return out, ~hit.reshape(h, w)

    def _texture(self, bg, d4, ie, hit, w, rows, cloud_alpha) -> None:
        """Fine sky texture, in place on the sky rows of `bg`: bg *= 1 + a n, n the unit-std tile at the
        ray's stereographic direction (x, y) / (1 + z) (anchored to the world, not to the camera), a the
        preset's amplitude (clear sky + cloud cover x texture_cloud), faded in above the horizon. rows: the
        image rows that contain sky (non-empty); cloud_alpha: the cloud cover on those rows, or None."""
        r0, r1 = int(rows[0]), int(rows[-1]) + 1
        sl = slice(r0 * w, r1 * w)
        d = d4[sl]
        k = SKY_TEX_PER_UNIT / np.maximum(1.0 + d[:, 2], 0.05)
        tu = (d[:, 0] * k + 4096.0).astype(np.int32) & (SKY_TEX - 1)  # offset: truncation = floor
        tv = (d[:, 1] * k + 4096.0).astype(np.int32) & (SKY_TEX - 1)
        n = np.take(self._tex, tv * SKY_TEX + tu)
        iel = ie[sl]
        amp = np.take(self._tex_amp, iel)
        if cloud_alpha is not None and self.preset.texture_cloud > 0.0:
            amp = amp + cloud_alpha.reshape(-1) * np.take(self._tex_amp_cloud, iel)
        g = 1.0 + amp * n
        g[hit[sl]] = 1.0
        band = bg[r0:r1].astype(np.float32) * g.reshape(r1 - r0, w, 1)
        bg[r0:r1] = np.clip(band + 0.5, 0.0, 255.0).astype(np.uint8)

    def _layered_haze(self, flat_depth: np.ndarray, dz: np.ndarray, z0: float) -> np.ndarray:
        """Haze fraction with density exp(-z / H) relative to the ground: the optical depth along a ray
        of range R from height z0 with vertical direction dz is k R exp(-z0 / H) (1 - exp(-x)) / x,
        x = R dz / H. Looking down from height sees through thinner air than along the ground."""
        hs = self.preset.haze_scale_height_m
        rng_m = flat_depth * self._inv_rayz
        x = rng_m * (dz / hs)
        small = np.abs(x) < 1e-4
        g = np.where(small, 1.0, -np.expm1(-x) / np.where(small, 1.0, x))
        tau = self._haze_k * math.exp(-max(z0, 0.0) / hs) * rng_m * g
        return (-np.expm1(-tau)).astype(np.float32)

    def _bloom(self, out: np.ndarray, cos_sun: np.ndarray, cos_axis: float) -> np.ndarray:
        """Lens bloom around the sun (over sky and geometry alike) plus a veil when it faces the sun."""
        p = self.preset
        b = p.glare * np.exp((cos_sun - 1.0) / 0.015) + p.veil * max(cos_axis, 0.0) ** 8
        add = (b[:, None] * (np.asarray(p.glow, np.float32) * 255.0)).clip(0, 255).astype(np.uint8)
        return cv2.add(out, add.reshape(out.shape))
