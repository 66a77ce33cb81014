"""The onboard video (like the paper's Figure 6): camera image | segmentation with the horizon line and
bin borders | bin sums against the labelled tau_b threshold over a bin axis, side by side, written as
H.264 (yuv420p, the mp4 that browsers play) by the ffmpeg that imageio-ffmpeg ships.

Panels are the camera size scaled up by `scale` (nearest neighbour, so pixels stay visible).
"""

from __future__ import annotations

from pathlib import Path

import cv2
import imageio_ffmpeg
import numpy as np

from ssa_sim.sim.observers import CameraFrame as CameraTick

AXIS_PX = 30  # height of the bin axis strip under the bars: indices, then the caption


def _text(img: np.ndarray, text: str, centre_bottom: tuple[int, int], size: float, colour) -> None:
    """`text` centred on x, its baseline at y."""
    (tw, _), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, size, 1)
    x, y = centre_bottom
    cv2.putText(img, text, (x - tw // 2, y), cv2.FONT_HERSHEY_SIMPLEX, size, colour, 1, cv2.LINE_AA)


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
        self._writer = None  # imageio_ffmpeg.write_frames generator, primed on the first frame
        self._size: tuple[int, int] | None = None  # (width, height), even
        self._n = 0
        self.frames_written = 0

    def __call__(self, tick: CameraTick) -> None:
        self._n += 1
        if (self._n - 1) % self.every:
            return
        img = self.compose(tick)
        if self._writer is None:
            h, w = img.shape[:2]
            self._size = (w + w % 2, h + h % 2)  # yuv420p halves the chroma: even sides only
            # veryfast: 1.7x faster than fast for a 10 % larger file; ultrafast triples the size
            self._writer = imageio_ffmpeg.write_frames(
                str(self.path), self._size, pix_fmt_in="bgr24", pix_fmt_out="yuv420p", fps=self.fps,
                codec="libx264", macro_block_size=1, ffmpeg_log_level="error",
                output_params=["-preset", "veryfast", "-crf", "20", "-movflags", "+faststart"],
            )  # fmt: skip
            self._writer.send(None)
        w, h = self._size
        if img.shape[:2] != (h, w):
            img = cv2.copyMakeBorder(img, 0, h - img.shape[0], 0, w - img.shape[1], cv2.BORDER_REPLICATE)
        self._writer.send(np.ascontiguousarray(img))
        self.frames_written += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()  # ffmpeg finishes the file (moov atom) here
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
        """Filtered bin sums (px) as bars over a bin-index axis; the tau_b threshold as a labelled red line."""
        img = np.full((h, w, 3), 235, np.uint8)
        bins = np.asarray(det.bins, dtype=float)
        n = len(bins)
        top = max(float(bins.max()) if n else 1.0, 2.0 * self.tau_b_px, 1.0)
        base = h - AXIS_PX  # the bars stand on the axis; its labels go below
        scale = (base - 22) / top  # 22 px at the top: the status line
        bw = w / max(n, 1)
        font, grey, black = cv2.FONT_HERSHEY_SIMPLEX, (60, 60, 60), (0, 0, 0)
        every = max(1, int(np.ceil(22 / bw)))  # index labels at least 22 px apart
        for i, b in enumerate(bins):
            x0, x1 = int(i * bw) + 2, int((i + 1) * bw) - 2
            cv2.rectangle(img, (x0, base - int(round(b * scale))), (x1, base), grey, -1)
            if i % every == 0:
                xc = int((i + 0.5) * bw)
                cv2.line(img, (xc, base), (xc, base + 3), black, 1)
                _text(img, str(i), (xc, base + 13), 0.35, black)
        cv2.line(img, (0, base), (w - 1, base), black, 1)
        _text(img, "bin index", (w // 2, h - 3), 0.35, black)
        yt = base - int(round(self.tau_b_px * scale))
        cv2.line(img, (0, yt), (w - 1, yt), (0, 0, 255), 1)
        (tw, th), _ = cv2.getTextSize(label := f"tau_b {self.tau_b_px:g} px", font, 0.4, 1)
        # on a patch of background, so that a tall bar does not hide the value
        cv2.rectangle(img, (w - tw - 8, yt - th - 7), (w - 1, yt - 1), (235, 235, 235), -1)
        cv2.putText(img, label, (w - tw - 4, yt - 4), font, 0.4, (0, 0, 255), 1, cv2.LINE_AA)
        return img
