"""compare-sets' measure (ssa_sim.tools.realism): symmetric, zero on itself, grows with a shift."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from ssa_sim.errors import InputError
from ssa_sim.tools.realism import feature_distance, sample_folder

REAL = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "sky"


def write_set(folder: Path, n: int, seed: int, sky_bgr=(235, 215, 200), ground_bgr=(60, 110, 86), noise=12.0):
    rng = np.random.default_rng(seed)
    (folder / "images").mkdir(parents=True)
    (folder / "masks").mkdir()
    for i in range(n):
        h = int(rng.integers(40, 90))
        img = np.empty((120, 160, 3), np.float64)
        img[:h] = sky_bgr
        img[h:] = ground_bgr
        img += rng.normal(0, noise, img.shape)
        mask = np.zeros((120, 160), np.uint8)
        mask[:h] = 255
        cv2.imwrite(str(folder / "images" / f"f{i:03d}.png"), np.clip(img, 0, 255).astype(np.uint8))
        cv2.imwrite(str(folder / "masks" / f"f{i:03d}.png"), mask)
    return folder


def test_zero_on_itself_and_symmetric(tmp_path: Path):
    a = sample_folder(write_set(tmp_path / "a", 6, 0))
    b = sample_folder(write_set(tmp_path / "b", 6, 1, sky_bgr=(250, 240, 235)))
    assert feature_distance(a, a) == 0.0
    assert feature_distance(a, b) == feature_distance(b, a) > 0.0


def test_grows_with_the_shift(tmp_path: Path):
    a = sample_folder(write_set(tmp_path / "a", 6, 0))
    near = sample_folder(write_set(tmp_path / "near", 6, 1))  # same look, other frames
    far = sample_folder(
        write_set(tmp_path / "far", 6, 1, sky_bgr=(200, 200, 200), ground_bgr=(90, 90, 120), noise=3)
    )
    assert feature_distance(a, near) < 0.5 * feature_distance(a, far)


def test_bad_folder(tmp_path: Path):
    with pytest.raises(InputError):
        sample_folder(tmp_path)


@pytest.mark.skipif(not (REAL / "horizon_uav" / "val").is_dir(), reason="real data not present")
def test_discriminates_real_sets():
    # another flight of the same UAV is much closer than street scenes (CamVid): the measure is at least
    # as discriminating as the yardstick (CamVid 3.7x train-to-val there)
    train, val = sample_folder(REAL / "horizon_uav" / "train"), sample_folder(REAL / "horizon_uav" / "val")
    camvid = sample_folder(REAL / "camvid" / "val")
    base = feature_distance(train, val)
    assert feature_distance(camvid, val) > 3.7 * base
