"""The onboard video (like the paper's Figure 6): camera image | segmentation with the horizon line and
bin borders | bin sums against the threshold, side by side, written with cv2.VideoWriter (mp4v).

Panels are the camera size scaled up by `scale` (nearest neighbour, so pixels stay visible).
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ssa_sim.sim.observers import CameraFrame as CameraTick


def _bgr(rgb: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(rgb[:, :, ::-1])


class OnboardVideo:
    """Collects camera ticks and writes them to `path` (open on the first frame, close with `close()`)."""

    def __init__(self, path: str | Path, fps: float, tau_b_px: float, every: int = 1, scale: int = 3):
        self.path = Path(path)
        self.fps = float(fps) / max(1, every)
        self.tau_b_px = float(tau_b_px)
        self.every = max(1, int(every))
        self.scale = int(scale)
        self._writer: cv2.VideoWriter | None = None
        self._n = 0
        self.frames_written = 0

    def __call__(self, tick: CameraTick) -> None:
        self._n += 1
        if (self._n - 1) % self.every:
            return
        img = self.compose(tick)
        if self._writer is None:
            h, w = img.shape[:2]
            self._writer = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*"mp4v"), self.fps, (w, h))
            if not self._writer.isOpened():
                raise RuntimeError(f"cv2.VideoWriter could not open {self.path}")
        self._writer.write(img)
        self.frames_written += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None

    def compose(self, tick: CameraTick) -> np.ndarray:
        """(H*s, 3*W*s, 3) uint8 BGR frame."""
        s = self.scale
        h, w = tick.sky_mask.shape
        cam = cv2.resize(_bgr(tick.rgb), (w * s, h * s), interpolation=cv2.INTER_NEAREST)
        seg = np.where(tick.sky_mask[:, :, None], 255, 0).astype(np.uint8).repeat(3, axis=2)
        seg = cv2.resize(seg, (w * s, h * s), interpolation=cv2.INTER_NEAREST)
        det = tick.detection
        hor = det.horizon
        ends = hor.endpoints_in_image()
        if ends is not None:
            (u0, v0), (u1, v1) = ends
            p0 = (int(round((u0 + 0.5) * s)), int(round((v0 + 0.5) * s)))
            p1 = (int(round((u1 + 0.5) * s)), int(round((v1 + 0.5) * s)))
            cv2.line(seg, p0, p1, (255, 128, 0), 2)
            cv2.line(cam, p0, p1, (255, 128, 0), 1)
            self._draw_bin_borders(seg, det, s)
        bars = self._bars(det, h * s, w * s)
        out = np.concatenate([cam, seg, bars], axis=1)
        label = f"t {tick.time_s:6.1f} s  S_all {det.s_all:6.0f}  max S_b {det.s_b_max:5.0f}"
        label += tick.label  # the policy's status text
        cv2.putText(out, label, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 255), 1, cv2.LINE_AA)
        if tick.banner:
            cv2.putText(
                out, tick.banner, (4, h * s - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 255), 2, cv2.LINE_AA
            )
        return out

    @staticmethod
    def _draw_bin_borders(img: np.ndarray, det, s: int) -> None:
        """Borders of the bins: lines orthogonal to the horizon (earth) or vertical (body)."""
        meas = det.measurement
        hor = det.horizon
        n = len(det.bins)
        bw = meas.bin_width_px
        h, w = img.shape[0] // s, img.shape[1] // s
        for k in range(n + 1):
            if meas.mode == "body" or hor.at_infinity:
                u = k * bw - 0.5
                p_top, p_hor = (u, -0.5), (u, hor.v_at(u) if not hor.at_infinity else h)
            else:
                foot = hor.foot_px + (k - n / 2) * bw * hor.tangent_px
                p_hor = (float(foot[0]), float(foot[1]))
                up = foot + 4 * (w + h) * hor.normal_px
                p_top = (float(up[0]), float(up[1]))
            a = (int(round((p_hor[0] + 0.5) * s)), int(round((p_hor[1] + 0.5) * s)))
            b = (int(round((p_top[0] + 0.5) * s)), int(round((p_top[1] + 0.5) * s)))
            try:
                cv2.line(img, a, b, (0, 160, 255), 1)
            except cv2.error:  # coordinates out of OpenCV's range: skip that border
                pass

    def _bars(self, det, h: int, w: int) -> np.ndarray:
        """Filtered bin sums as bars; the tau_b threshold as a red line."""
        img = np.full((h, w, 3), 235, np.uint8)
        bins = np.asarray(det.bins, dtype=float)
        n = len(bins)
        top = max(float(bins.max()) if n else 1.0, 2.0 * self.tau_b_px, 1.0)
        bw = w / max(n, 1)
        for i, b in enumerate(bins):
            bh = int(round(b / top * (h - 20)))
            x0, x1 = int(i * bw) + 2, int((i + 1) * bw) - 2
            cv2.rectangle(img, (x0, h - bh), (x1, h - 1), (60, 60, 60), -1)
        yt = h - int(round(self.tau_b_px / top * (h - 20)))
        cv2.line(img, (0, yt), (w - 1, yt), (0, 0, 255), 1)
        return img
