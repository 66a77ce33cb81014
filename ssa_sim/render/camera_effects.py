"""The camera after rendering: what a real small camera (or a 2010 analogue FPV link) does to a frame.

    fx = CameraEffects(CameraEffectsConfig(preset="uav_cmos"), seed=3)
    out = fx.apply(frame.rgb, dt_s=1/30, body_rates_radps=(p, q, r), velocity_body_mps=(u, v, w),
                   depth_m=frame.depth_m)            # uint8 HxWx3
    mask = fx.warp_mask(frame.sky_mask)              # the ground truth through the same lens geometry

Pipeline, in the order light meets it (each stage off when its parameter is 0 / "none"):
  1. auto-exposure meters the incoming frame (mean luma) and moves its gain towards the target with a
     first-order lag in log-gain (`ae_tau_s`); the first frame after `reset` starts settled;
  2. lens: radial distortion (k1, remap; the corners keep the rendered field of view) and analogue
     line jitter (a per-row horizontal shift) in one remap; motion blur along the image flow of the
     body rates and the lateral velocity over `exposure_time_s`; vignetting (cos^4-like fall-off);
  3. colour: white balance (R and B gains, an Ornstein-Uhlenbeck drift in log-gain) and saturation,
     one 3x3 matrix in the encoded domain;
  4. sensor noise: one Gaussian field added before the exposure gain, so the gain amplifies it as an
     analogue gain does. Shot noise is ~constant in gamma-encoded units (the gamma ~1/2 transfer
     stabilises its variance), so shot and read noise are combined in quadrature into one sigma;
  5. exposure gain, veiling flare (a fraction of the mean light added everywhere: lifted blacks, low
     contrast) and a soft highlight shoulder, one 256-entry look-up table; then the ISP's sharpening;
  6. link: analogue chroma smear, noise bands and dropouts; or JPEG at a chosen quality.
Every random draw comes from `child_rng(seed, "camera.effects")`; the noise field is a pre-drawn bank
read at a random offset per frame (drawing 57,600 normals per frame would cost 0.6 ms).
The reasoning and the measurements are in docs/rendering.md ("Camera realism").
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ssa_sim.render.camera_effects_config import PRESETS, CameraEffectsConfig, resolve
from ssa_sim.rng import child_rng

__all__ = ["CameraEffects"]

_GAMMA = 2.2  # the renderer's frames are treated as gamma-2.2 encoded
_LUMA = np.array([0.299, 0.587, 0.114])
_NOISE_BANK_FRAMES = 3


def _tone_lut(gain: float, flare_add: float, knee: float, contrast: float = 1.0) -> np.ndarray:
    """256-entry table: encoded in -> linear, + flare, x gain, soft shoulder above `knee`, encoded out
    (raised to `contrast`)."""
    x = (np.arange(256) / 255.0) ** _GAMMA
    y = x * gain + flare_add
    if knee < 1.0:
        # exponential shoulder: continuous slope at the knee, approaches 1 (white) asymptotically
        over = np.maximum(y - knee, 0.0)
        y = np.where(y > knee, knee + (1.0 - knee) * (1.0 - np.exp(-over / (1.0 - knee))), y)
    y = np.clip(y, 0.0, 1.0) ** (contrast / _GAMMA)
    return (y * 255.0 + 0.5).astype(np.uint8)


class CameraEffects:
    """The post-render camera of one run. `apply` is called once per camera frame, in order."""

    def __init__(self, cfg: CameraEffectsConfig, seed: int) -> None:
        self.cfg = cfg
        self.params = p = resolve(cfg)
        self.active = p != PRESETS["ideal"]
        self._shape: tuple[int, int] | None = None
        self._luts: dict[tuple[int, int], np.ndarray] = {}
        self._geometry: dict[tuple[int, int], tuple] = {}  # per frame size: vignette, lens maps
        self._fx_override: float | None = None
        # per-run constants of apply (the same expressions it used to evaluate per frame)
        target = min(p["ae_target"] * 2.0 ** (p["ev_bias"] / _GAMMA), 0.99)
        self._log_target = math.log(target)
        self._lg_max = math.log(p["ae_max_gain"])
        self._colour = p["saturation"] != 1.0 or p["wb_drift"] > 0 or p["wb_warmth"] != 0
        sat = p["saturation"]
        self._sat_matrix = (sat * np.eye(3) + (1.0 - sat) * np.tile(_LUMA, (3, 1))).astype(np.float32)
        # JPEG takes BGR. When the colour matrix runs and no later stage mixes channels (noise, tone,
        # sharpening and the analogue faults treat R, G and B alike; the chroma smear does not), the
        # matrix writes B, G, R directly and the codec needs no conversion; otherwise one cvtColor.
        self._jpeg = p["compression"] == "jpeg"
        self._bgr = self._jpeg and self._colour and p["chroma_smear_px"] == 0
        if self._bgr:
            self._sat_matrix = np.ascontiguousarray(self._sat_matrix[::-1])
        self._jpeg_params = [int(cv2.IMWRITE_JPEG_QUALITY), int(p["jpeg_quality"])]
        self._dt_s: float | None = None  # the dt of the cached per-dt factors below
        self.reset(seed)

    # ---- life cycle -----------------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Start a new run: fresh random stream, exposure to be settled on the next frame, WB re-drawn."""
        self.seed = int(seed)
        self._log_gain: float | None = None
        self.gain = 1.0
        self._rng = None
        self._wb = (0.0, 0.0)  # R and B log-gain drift
        self._bank = None
        self._shape = None
        if not self.active:
            return  # ideal: no random numbers at all
        self._rng = child_rng(self.seed, "camera.effects")
        p = self.params
        if p["wb_drift"] > 0:
            wb = self._rng.normal(0.0, p["wb_drift"], 2)
            self._wb = (float(wb[0]), float(wb[1]))

    def _setup(self, h: int, w: int) -> None:
        """The run's noise bank (drawn from its stream on the first frame) and the per-size tables."""
        p = self.params
        self._shape = (h, w)
        sigma = math.hypot(p["shot_noise_dn"], p["read_noise_dn"])
        if sigma > 0:
            z = self._noise_field(h, w, p)
            z *= sigma
            # rounded and clipped to +-255 (float32 holds these integers exactly), then its positive and
            # negative parts as uint8: add one, subtract the other (saturating, 2 cheap ops per frame)
            np.rint(z, out=z)
            np.clip(z, -255.0, 255.0, out=z)
            self._bank_pos = np.maximum(z, 0.0).astype(np.uint8)
            np.negative(z, out=z)
            self._bank_neg = np.maximum(z, 0.0).astype(np.uint8)
            self._bank = True
        else:
            self._bank = None
        geometry = self._geometry.get((h, w))
        if geometry is None:
            geometry = self._geometry[(h, w)] = self._lens_tables(h, w, p)
        self._vig, self._base_x, self._base_y, self._maps = geometry
        self._last_maps = self._maps

    @staticmethod
    def _lens_tables(h: int, w: int, p: dict) -> tuple:
        """Vignette (HxWx3 uint8, or None) and the lens remap: base maps (float32) and fixed maps."""
        u = (np.arange(w, dtype=np.float64) - (w - 1) / 2) / (w / 2)
        v = (np.arange(h, dtype=np.float64) - (h - 1) / 2) / (w / 2)
        uu, vv = np.meshgrid(u, v)
        r2 = uu**2 + vv**2
        r2c = float(r2.max())
        vig = None
        if p["vignetting"] > 0:
            # linear fall-off 1 - a (r / r_corner)^2 (cos^4 to second order), applied to encoded values
            lin = 1.0 - p["vignetting"] * r2 / r2c
            enc = np.clip(lin, 1e-3, 1.0) ** (1.0 / _GAMMA)
            vig = np.repeat((enc * 255.0 + 0.5).astype(np.uint8)[..., None], 3, axis=2)
        k1 = p["distortion_k1"]
        base_x = base_y = maps = None
        if k1 != 0.0:
            # output (distorted) pixel -> source (pinhole) pixel: x_s = s x_d (1 + k1 r_d^2); s keeps the
            # corners at the corners, so no border appears and the diagonal field of view is unchanged
            s = 1.0 / (1.0 + k1 * r2c)
            f = s * (1.0 + k1 * r2)
            base_x = (uu * f * (w / 2) + (w - 1) / 2).astype(np.float32)
            base_y = (vv * f * (w / 2) + (h - 1) / 2).astype(np.float32)
        elif p["line_jitter_px"] > 0:
            base_x = np.broadcast_to(np.arange(w, dtype=np.float32), (h, w)).copy()
            base_y = np.broadcast_to(np.arange(h, dtype=np.float32)[:, None], (h, w)).copy()
        if base_x is not None and p["line_jitter_px"] == 0:
            maps = cv2.convertMaps(base_x, base_y, cv2.CV_16SC2)
        return vig, base_x, base_y, maps

    def _noise_field(self, h: int, w: int, p: dict) -> np.ndarray:
        """Unit-variance noise for _NOISE_BANK_FRAMES frames, flat (frames*h*w*3,): a common (luma) part and
        a per-channel part, each blurred by `noise_grain_px` and renormalised."""
        rows = h * _NOISE_BANK_FRAMES
        common = self._rng.standard_normal((rows, w, 1), dtype=np.float32)
        chroma = self._rng.standard_normal((rows, w, 3), dtype=np.float32)
        g = p["noise_grain_px"]
        if g > 0:
            common = cv2.GaussianBlur(common, (0, 0), g)[..., None]
            chroma = cv2.GaussianBlur(chroma, (0, 0), g)
            common /= max(float(common.std()), 1e-6)
            chroma /= max(float(chroma.std()), 1e-6)
        c = p["noise_chroma"]
        chroma *= math.sqrt(c)  # sqrt(1 - c) common + sqrt(c) chroma, in place
        common *= math.sqrt(1.0 - c)
        chroma += common
        return chroma.reshape(-1)

    def set_focal(self, fx_px: float) -> None:
        """The renderer camera's focal length in pixels (motion blur converts rad/s to px/s with it)."""
        self._fx_override = float(fx_px)

    # ---- per frame --------------------------------------------------------------------------------
    def apply(
        self,
        rgb: np.ndarray,
        *,
        dt_s: float,
        body_rates_radps=(0.0, 0.0, 0.0),
        velocity_body_mps=(0.0, 0.0, 0.0),
        depth_m: np.ndarray | None = None,
    ) -> np.ndarray:
        """The camera's output for the rendered frame `rgb` (uint8 HxWx3), `dt_s` after the last one.

        body_rates_radps: (p, q, r) about body forward-right-down; velocity_body_mps: (u, v, w) in the
        same frame; depth_m: HxW z-depth (inf for sky), used for the translational part of the blur.
        """
        if not self.active:
            return rgb
        p = self.params
        h, w = rgb.shape[:2]
        if self._shape != (h, w):
            self._setup(h, w)
        rng = self._rng
        if dt_s != self._dt_s:
            self._set_dt(dt_s)
        # 1. auto-exposure: meter the incoming light, lag the log-gain
        mean = cv2.mean(rgb)
        luma = (0.299 * mean[0] + 0.587 * mean[1] + 0.114 * mean[2]) / 255.0
        want = _GAMMA * (self._log_target - math.log(max(luma, 1e-3)))  # linear gain that maps luma to target
        want = min(max(want, -self._lg_max), self._lg_max)
        if self._log_gain is None or p["ae_tau_s"] <= 0:
            self._log_gain = want
        else:
            self._log_gain += self._ae_step * (want - self._log_gain)
        self.gain = math.exp(self._log_gain)
        img = rgb
        # 2. lens geometry (+ line jitter)
        maps = self._maps
        if p["line_jitter_px"] > 0:
            jit = rng.normal(0.0, p["line_jitter_px"], h).astype(np.float32)
            maps = cv2.convertMaps(self._base_x + jit[:, None], self._base_y, cv2.CV_16SC2)
        self._last_maps = maps
        if maps is not None:
            img = cv2.remap(img, maps[0], maps[1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        img = self._motion_blur(img, p, body_rates_radps, velocity_body_mps, depth_m)
        if self._vig is not None:
            img = cv2.multiply(img, self._vig, scale=1.0 / 255.0)
        # 3. white balance + saturation in one matrix
        if self._wb_step is not None:
            a, s = self._wb_step  # Ornstein-Uhlenbeck in log-gain: stationary std wb_drift, time wb_tau_s
            z = rng.standard_normal(2)
            self._wb = (a * self._wb[0] + s * float(z[0]), a * self._wb[1] + s * float(z[1]))
        if self._colour:
            wr, wb = self._wb[0] + p["wb_warmth"], self._wb[1] - p["wb_warmth"]
            gains = np.array([[math.exp(wr / _GAMMA)], [1.0], [math.exp(wb / _GAMMA)]], np.float32)
            if self._bgr:
                gains = gains[::-1]  # rows of the matrix are the output channels: B, G, R
            img = cv2.transform(img, gains * self._sat_matrix)
        # 4. noise, before the gain
        if self._bank is not None:
            n = h * w * 3
            o = int(rng.integers(0, n * (_NOISE_BANK_FRAMES - 1) // 3)) * 3  # whole pixels: channels apart
            img = cv2.add(img, self._bank_pos[o : o + n].reshape(h, w, 3))
            cv2.subtract(img, self._bank_neg[o : o + n].reshape(h, w, 3), dst=img)  # img is ours by now
        # 5. exposure gain, flare, shoulder
        flare_add = p["flare"] * (luma**_GAMMA) * self.gain
        # tables for gain steps of 1/100 in log-gain (0.014 stop) and flare steps of 0.002 are cached
        key = (round(self._log_gain * 100.0), round(flare_add * 500.0))
        lut = self._luts.get(key)
        if lut is None:
            if len(self._luts) > 4096:
                self._luts.clear()
            lut = self._luts[key] = _tone_lut(
                math.exp(key[0] / 100.0), key[1] / 500.0, p["highlight_knee"], p["contrast"]
            )
        img = cv2.LUT(img, lut)
        if p["sharpen"] > 0:
            # the ISP's unsharp mask img + a (img - blur3x3), saturating (2x faster than one filter2D)
            a = p["sharpen"]
            img = cv2.addWeighted(img, 1.0 + a, cv2.GaussianBlur(img, (3, 3), 0), -a, 0.0)
        # 6. link
        if p["chroma_smear_px"] > 0:
            img = self._chroma_smear(img, p["chroma_smear_px"])
        if p["noise_band_rate"] > 0 or p["dropout_prob"] > 0:
            img = self._analog_faults(img, p, rng)
        if self._jpeg:
            # the codec takes BGR (its luma weights and its Cb / Cr planes must see the right channels);
            # it decodes to RGB directly
            ok, buf = cv2.imencode(
                ".jpg", img if self._bgr else cv2.cvtColor(img, cv2.COLOR_RGB2BGR), self._jpeg_params
            )
            img = cv2.imdecode(buf, cv2.IMREAD_COLOR_RGB)
        return img

    def warp_mask(self, mask: np.ndarray) -> np.ndarray:
        """The ground-truth mask (HxW bool or uint8) through the last frame's lens geometry (nearest)."""
        maps = self._last_maps if self.active else None
        if maps is None:
            return mask
        m8 = mask.astype(np.uint8)
        out = cv2.remap(m8, maps[0], maps[1], cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
        return out.astype(bool) if mask.dtype == bool else out

    # ---- stages -----------------------------------------------------------------------------------
    def _set_dt(self, dt_s: float) -> None:
        """The factors of the exposure lag and of the white-balance drift for frames dt_s apart."""
        p = self.params
        self._dt_s = dt_s
        self._ae_step = 1.0 - math.exp(-max(dt_s, 0.0) / p["ae_tau_s"]) if p["ae_tau_s"] > 0 else 0.0
        self._wb_step = None
        if p["wb_drift"] > 0 and dt_s > 0:
            a = math.exp(-dt_s / p["wb_tau_s"])
            self._wb_step = (a, math.sqrt(1.0 - a * a) * p["wb_drift"])

    def _motion_blur(self, img, p, rates, vel, depth) -> np.ndarray:
        t = p["exposure_time_s"]
        if t <= 0:
            return img
        h, w = img.shape[:2]
        fx = self._fx_override or (w / 2) / math.tan(math.radians(45.0))  # default: the 90 deg camera
        pr, qr, rr = (float(x) for x in rates)
        _, vy, vz = (float(x) for x in vel)
        d = math.inf
        if depth is not None and (vy != 0.0 or vz != 0.0):
            # The median depth (0.1 ms) only matters if the blur may reach half a pixel: the nearest depth
            # bounds the translational flow, |du| <= |fx r| + |fx vy| / near, and most frames stay under
            # the threshold with that bound (near nan or <= 0: no bound, the exact way below).
            near = float(depth.min())
            bound_u = abs(fx * rr) + abs(fx * vy) / near if near > 0.0 else math.inf
            bound_v = abs(fx * qr) + abs(fx * vz) / near if near > 0.0 else math.inf
            if t * math.hypot(bound_u, bound_v, abs(pr) * w / 3.0) < 0.499:
                return img
            finite = depth[np.isfinite(depth)]
            if finite.size:
                d = float(np.median(finite))
        # image flow (px/s): yaw rate moves the scene left, pitch rate down; lateral and vertical
        # velocity move the ground (at its median depth) the other way; roll adds a rotation whose mean
        # speed over the frame is |p| x (mean radius ~ w/3), folded into the length along the same line
        du = -fx * rr - (fx * vy / d if math.isfinite(d) else 0.0)
        dv = fx * qr - (fx * vz / d if math.isfinite(d) else 0.0)
        length = t * math.hypot(du, dv)
        roll_len = t * abs(pr) * w / 3.0
        total = math.hypot(length, roll_len)
        if total < 0.5:
            return img  # below half a pixel the kernel is the identity
        ang = math.atan2(dv, du) if length > 1e-9 else 0.0
        n = min(int(math.ceil(total)) | 1, 31)
        k = np.zeros((n, n), np.float32)
        c = n // 2
        for i in range(n):
            s = (i - c) * total / max(n - 1, 1)
            x, y = c + s * math.cos(ang), c + s * math.sin(ang)
            k[min(max(int(round(y)), 0), n - 1), min(max(int(round(x)), 0), n - 1)] += 1.0
        k /= k.sum()
        return cv2.filter2D(img, -1, k, borderType=cv2.BORDER_REPLICATE)

    @staticmethod
    def _chroma_smear(img: np.ndarray, px: float) -> np.ndarray:
        # composite video carries chroma in a narrow band: smear Cr/Cb horizontally, keep luma
        ycc = cv2.cvtColor(img, cv2.COLOR_RGB2YCrCb)
        k = int(2 * math.ceil(2 * px) + 1)
        ycc[..., 1:] = cv2.GaussianBlur(ycc[..., 1:], (k, 1), px)
        return cv2.cvtColor(ycc, cv2.COLOR_YCrCb2RGB)

    @staticmethod
    def _analog_faults(img: np.ndarray, p: dict, rng: np.random.Generator) -> np.ndarray:
        h, w = img.shape[:2]
        img = img.copy()
        for _ in range(int(rng.poisson(p["noise_band_rate"]))):
            # a band of interference: strong noise, brightened, a few rows high
            r0 = int(rng.integers(0, h))
            hh = int(rng.integers(2, max(h // 12, 3)))
            band = img[r0 : r0 + hh].astype(np.int16)
            band += rng.normal(25.0, 35.0, band.shape[:2])[..., None].astype(np.int16)
            img[r0 : r0 + hh] = np.clip(band, 0, 255).astype(np.uint8)
        if rng.random() < p["dropout_prob"]:
            # loss of sync: the lower part of the frame is snow
            r0 = int(rng.integers(0, h))
            snow = rng.integers(0, 256, (h - r0, w), dtype=np.uint8)
            img[r0:] = snow[..., None]
        return img
