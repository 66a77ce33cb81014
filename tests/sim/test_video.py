"""onboard.mp4: H.264 that browsers play, and a bins panel with a bin axis and a labelled threshold."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ssa_sim.perception.bins import HorizonBinner
from ssa_sim.perception.detector import Detector
from ssa_sim.policies.config import SsaConfig
from ssa_sim.render.camera import CameraModel
from ssa_sim.sim.observers import CameraFrame
from ssa_sim.sim.video import OnboardVideo

CAM = CameraModel()
H, W = CAM.height, CAM.width
TAU_B = 40.0


def tick(t: float, cols=slice(60, 80)) -> CameraFrame:
    sky = np.ones((H, W), bool)
    sky[H // 2 - 20 :, cols] = False  # a tower in the middle
    meas = HorizonBinner(CAM, 10, "earth").measure(sky, np.zeros((H, W), np.float32), 0.0, 0.0)
    det = Detector(SsaConfig(filter_tau_s=0.0, tau_b_px=TAU_B)).update(meas, 0.1)
    rgb = np.zeros((H, W, 3), np.uint8)
    rgb[sky] = (120, 170, 230)
    return CameraFrame(t, rgb, sky, det, avoiding=False, label="  test", banner="")


@pytest.mark.parametrize("scale", [3, 1])  # 3: the default size
def test_video_is_h264(tmp_path, scale):
    path = tmp_path / "onboard.mp4"
    v = OnboardVideo(path, 30.0, TAU_B, scale=scale)
    for k in range(4):
        v(tick(k / 30))
    v.close()
    data = path.read_bytes()
    assert b"avc1" in data and b"mp4v" not in data  # the sample entry of the video track
    cap = cv2.VideoCapture(str(path))
    fourcc = int(cap.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little").decode("ascii", "replace").lower()
    assert fourcc in ("avc1", "h264"), fourcc
    ok, frame = cap.read()
    assert ok and frame.shape == (H * scale, 3 * W * scale, 3)
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 4 == v.frames_written
    cap.release()


def test_odd_frame_size_is_padded_to_even(tmp_path):
    v = OnboardVideo(tmp_path / "o.mp4", 10.0, TAU_B)
    v.compose = lambda t: np.full((121, 301, 3), 100, np.uint8)  # odd sides: yuv420p needs even ones
    v(tick(0.0))
    v.close()
    cap = cv2.VideoCapture(str(tmp_path / "o.mp4"))
    ok, frame = cap.read()
    assert ok and frame.shape == (122, 302, 3)


def test_bins_panel_has_a_bin_axis_and_a_labelled_threshold():
    v = OnboardVideo("unused.mp4", 30.0, TAU_B)
    det = tick(0.0).detection
    h, w = H * 3, W * 3
    img = v._bars(det, h, w)
    red = (img[:, :, 2] > 200) & (img[:, :, 1] < 80) & (img[:, :, 0] < 80)
    rows = np.flatnonzero(red.sum(axis=1) > 0.9 * w)
    assert len(rows) == 1  # the threshold line
    yt = rows[0]
    above = red[max(0, yt - 16) : yt - 1]
    assert above.sum() > 30, "no label (tau_b value) over the threshold line"
    # The value written is the threshold's: drawing the label for another value changes the pixels.
    other = OnboardVideo("unused.mp4", 30.0, TAU_B + 3.0)._bars(det, h, w)
    assert not np.array_equal(img[yt - 16 : yt - 1], other[yt - 16 : yt - 1])
    # The bin axis: a black baseline near the bottom and the bin indices under it, below every bar.
    axis = np.flatnonzero((img.max(axis=2) < 40).all(axis=1))
    assert len(axis) == 1 and axis[0] > h - 45, axis
    dark = (img[axis[0] + 4 :].max(axis=2) < 90).sum(axis=0)
    bw = w / len(det.bins)
    for i in range(len(det.bins)):
        assert dark[int(i * bw) + 2 : int((i + 1) * bw) - 2].sum() > 5, f"no label under bin {i}"


def test_composed_frame_keeps_its_size():
    img = OnboardVideo("unused.mp4", 30.0, TAU_B).compose(tick(0.0))
    assert img.shape == (H * 3, 3 * W * 3, 3) and img.dtype == np.uint8
