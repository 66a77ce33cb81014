"""Readers, pre-processing, splits and pixel sampling on tiny files written to tmp_path."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ssa_sim.errors import InputError
from ssa_sim.vision.datasets import (
    DatasetError,
    LabelledImage,
    labelme_mask,
    list_mask_folder,
    prefix_overlap,
    random_group_split,
    read_labelme,
    read_labelme_folder,
    read_mask,
    read_mask_folder,
    resize_crop,
    sample_pixels,
    sequence_prefix,
    split_by_prefix,
)
from ssa_sim.vision.features.compute import compute_features


def write_pair(root, name, rgb, mask, ext=".png"):
    (root / "images").mkdir(parents=True, exist_ok=True)
    (root / "masks").mkdir(parents=True, exist_ok=True)
    assert cv2.imwrite(str(root / "images" / f"{name}{ext}"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    assert cv2.imwrite(str(root / "masks" / f"{name}.png"), mask)


def tiny(h=6, w=8, seed=0):
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    mask = np.zeros((h, w), np.uint8)
    mask[: h // 2] = 255
    mask[0, 0] = 128
    return rgb, mask


# --- mask folders --------------------------------------------------------------------------------------------


def test_read_mask_folder_round_trip(tmp_path):
    a, ma = tiny(seed=1)
    b, mb = tiny(seed=2)
    write_pair(tmp_path, "0001TP_000010", a, ma)
    write_pair(tmp_path, "0006R0_f00020", b, mb)
    (tmp_path / "images" / "notes.txt").write_text("not an image")
    samples = read_mask_folder(tmp_path, size=None)
    assert [s.name for s in samples] == ["0001TP_000010", "0006R0_f00020"]
    assert np.array_equal(samples[0].rgb, a) and np.array_equal(samples[0].mask, ma)
    assert samples[1].source.endswith("0006R0_f00020.png")
    assert samples[0].sky_fraction == pytest.approx(23 / 47)
    small = read_mask_folder(tmp_path, size=4)
    assert small[0].rgb.shape == (4, 4, 3) and small[0].mask.shape == (4, 4)
    assert set(np.unique(small[0].mask)) <= {0, 128, 255}
    assert [s.name for s in read_mask_folder(tmp_path, None, names=["0006R0_f00020"])] == ["0006R0_f00020"]


def test_jpeg_images_are_read(tmp_path):
    rgb, mask = tiny()
    write_pair(tmp_path, "x", rgb, mask, ext=".jpg")
    (s,) = read_mask_folder(tmp_path, size=None)
    assert s.rgb.shape == rgb.shape and np.abs(s.rgb.astype(int) - rgb).mean() < 60  # lossy


def test_bad_mask_values_name_the_file(tmp_path):
    rgb, mask = tiny()
    mask[1, 1] = 7
    write_pair(tmp_path, "bad", rgb, mask)
    with pytest.raises(DatasetError, match=r"bad\.png.*0, 128 or 255.*7"):
        read_mask_folder(tmp_path)
    assert issubclass(DatasetError, InputError)


def test_size_mismatch_and_unreadable_files(tmp_path):
    rgb, mask = tiny()
    write_pair(tmp_path, "a", rgb, mask[:, :-1])
    with pytest.raises(DatasetError, match="a.png: mask is 7x6 but image a.png is 8x6"):
        read_mask_folder(tmp_path)
    other = tmp_path / "o"
    write_pair(other, "b", rgb, mask)
    (other / "images" / "b.png").write_bytes(b"garbage")
    with pytest.raises(DatasetError, match="b.png: cannot read image"):
        read_mask_folder(other)
    (other / "masks" / "b.png").unlink()
    with pytest.raises(DatasetError, match="no mask"):
        list_mask_folder(other)
    with pytest.raises(DatasetError, match="images/ missing"):
        list_mask_folder(tmp_path / "nowhere")


def test_colour_mask_with_equal_channels_is_accepted(tmp_path):
    mask = np.array([[0, 128], [255, 0]], np.uint8)
    p = tmp_path / "m.png"
    cv2.imwrite(str(p), np.dstack([mask] * 3))
    assert np.array_equal(read_mask(p), mask)
    cv2.imwrite(str(p), np.dstack([mask, mask, 255 - mask]))
    with pytest.raises(DatasetError, match="grey"):
        read_mask(p)


# --- pre-processing ------------------------------------------------------------------------------------------


def test_resize_crop_is_lmimresizecrop():
    # 6 x 10 -> scale 0.5 -> 3 x 5 -> centred crop 3 x 3 starting at column (5 - 3) // 2 = 1
    cols = np.repeat(
        np.repeat(np.arange(5, dtype=np.uint8)[None, :] * 50, 6, 0), 2, 1
    )  # 6 x 10, 2-wide stripes
    out = resize_crop(cols, 3, nearest=True)
    assert out.shape == (3, 3) and out[0].tolist() == [50, 100, 150]
    tall = np.zeros((300, 200, 3), np.uint8)
    tall[:150] = 200
    out = resize_crop(tall, 120)
    # 300 x 200 -> 180 x 120 -> rows 30..149 kept: the bright half covers rows 0..59 of the crop
    assert out.shape == (120, 120, 3)
    assert np.all(out[:58] == 200) and np.all(out[62:] == 0)
    up = resize_crop(np.full((60, 80, 3), 9, np.uint8), 120)  # enlarging works too
    assert up.shape == (120, 120, 3) and np.all(up == 9)


# --- LabelMe -------------------------------------------------------------------------------------------------

LABELME = """<annotation>
  <filename>scene.png</filename><folder>f</folder>
  <imagesize><nrows>10</nrows><ncols>12</ncols></imagesize>
  <object><name>Sky </name><deleted>0</deleted>
    <polygon><username>a</username>
      <pt><x>0</x><y>0</y></pt><pt><x>11</x><y>0</y></pt><pt><x>11</x><y>4</y></pt><pt><x>0</x><y>4</y></pt>
    </polygon></object>
  <object><name>building</name><deleted>0</deleted>
    <polygon><pt><x>8</x><y>2</y></pt><pt><x>11</x><y>2</y></pt><pt><x>11</x><y>9</y></pt><pt><x>8</x><y>9</y></pt>
    </polygon></object>
  <object><name>sky</name><deleted>1</deleted>
    <polygon><pt><x>0</x><y>6</y></pt><pt><x>3</x><y>6</y></pt><pt><x>3</x><y>9</y></pt></polygon></object>
</annotation>
"""


def test_labelme_mask_by_hand(tmp_path):
    xml = tmp_path / "scene.xml"
    xml.write_text(LABELME)
    mask = labelme_mask(xml)
    want = np.zeros((10, 12), np.uint8)
    want[0:5, 0:12] = 255  # the sky rectangle, boundary included
    want[2:10, 8:12] = 0  # the building listed after it is drawn on top
    assert np.array_equal(mask, want)  # the deleted sky triangle is not used


def test_labelme_reader_and_errors(tmp_path):
    (tmp_path / "Annotations" / "f").mkdir(parents=True)
    (tmp_path / "Images" / "f").mkdir(parents=True)
    (tmp_path / "Annotations" / "f" / "scene.xml").write_text(LABELME)
    rgb = np.random.default_rng(0).integers(0, 256, (10, 12, 3), dtype=np.uint8)
    cv2.imwrite(str(tmp_path / "Images" / "f" / "scene.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    (s,) = read_labelme_folder(tmp_path / "Annotations", tmp_path / "Images", size=None)
    assert s.name == "scene" and np.array_equal(s.rgb, rgb) and s.mask[0, 0] == 255 and s.mask[9, 0] == 0
    s2 = read_labelme(
        tmp_path / "Annotations" / "f" / "scene.xml", tmp_path / "Images" / "f" / "scene.png", 6
    )
    assert s2.rgb.shape == (6, 6, 3)
    bad = tmp_path / "bad.xml"
    bad.write_text("<annotation><object>")
    with pytest.raises(DatasetError, match="bad.xml: cannot parse"):
        labelme_mask(bad)
    nosize = tmp_path / "nosize.xml"
    nosize.write_text("<annotation><filename>x.jpg</filename></annotation>")
    with pytest.raises(DatasetError, match="imagesize"):
        labelme_mask(nosize)
    assert labelme_mask(nosize, (3, 4)).sum() == 0  # no sky object: an all-negative mask


# --- splits --------------------------------------------------------------------------------------------------


def test_split_by_prefix_keeps_sequences_whole():
    names = ["0001TP_1", "0001TP_2", "0006R0_f1", "0016E5_3", "Seq05VD_f0", "Seq05VD_f5"]
    assert sequence_prefix("0016E5_08159") == "0016E5"
    out = split_by_prefix(names)
    assert out == {
        "train": ["0006R0_f1", "0016E5_3"],
        "test": ["0001TP_1", "0001TP_2", "Seq05VD_f0", "Seq05VD_f5"],
    }
    with pytest.raises(ValueError, match="both"):
        split_by_prefix(names, {"train": ["0001TP"], "test": ["0001TP"]})
    r = random_group_split(names, 0.3, np.random.default_rng(0))
    assert sorted(r["train"] + r["test"]) == sorted(names) and r["test"]
    for n in r["test"]:
        assert not any(sequence_prefix(m) == sequence_prefix(n) for m in r["train"])
    assert r == random_group_split(names, 0.3, np.random.default_rng(0))


def test_prefix_overlap(tmp_path):
    rgb, mask = tiny()
    for split, names in {"train": ["A_1", "B_1"], "val": ["B_2"], "test": ["C_1"]}.items():
        for n in names:
            write_pair(tmp_path / split, n, rgb, mask)
    got = prefix_overlap({s: tmp_path / s for s in ("train", "val", "test")})
    assert got == {("train", "val"): ["B"]}


# --- sampling ------------------------------------------------------------------------------------------------


def marked_sample(seed, name):
    """R encodes ignore (255 where the mask is 128, else < 255); G is 255 on sky, 0 elsewhere."""
    rng = np.random.default_rng(seed)
    mask = rng.choice(np.array([0, 128, 255], np.uint8), size=(12, 10))
    rgb = np.zeros((12, 10, 3), np.uint8)
    rgb[..., 0] = np.where(mask == 128, 255, rng.integers(0, 255, mask.shape))
    rgb[..., 1] = np.where(mask == 255, 255, 0)
    return LabelledImage(name, rgb, mask)


def test_sample_pixels_excludes_ignored_and_matches_features():
    samples = [marked_sample(i, f"s{i}") for i in range(3)]
    X, y = sample_pixels(samples, [1, 2, 17], n=100, rng=np.random.default_rng(0))
    assert X.shape == (100, 3) and X.dtype == np.float32 and y.dtype == np.uint8
    assert np.all(X[:, 0] < 1.0)  # no ignored pixel
    assert np.array_equal(y, (X[:, 1] == 1.0).astype(np.uint8))
    assert 0 < y.mean() < 1
    # every row is a real pixel of some image
    pool = np.concatenate([compute_features(s.rgb, [1, 2, 17]).reshape(-1, 3) for s in samples])
    assert all((pool == row).all(axis=1).any() for row in X)
    X2, y2 = sample_pixels(samples, [1, 2, 17], n=100, rng=np.random.default_rng(0))
    assert np.array_equal(X, X2) and np.array_equal(y, y2)
    X3, _ = sample_pixels(samples, [1, 2, 17], n=100, rng=np.random.default_rng(1))
    assert not np.array_equal(X, X3)


def test_sample_pixels_takes_all_when_asked_for_more():
    samples = [marked_sample(i, f"s{i}") for i in range(2)]
    valid = sum(int(np.count_nonzero(s.mask != 128)) for s in samples)
    X, y = sample_pixels(samples, [1], n=10_000, rng=np.random.default_rng(0))
    assert len(X) == valid
    assert int(y.sum()) == sum(int(np.count_nonzero(s.mask == 255)) for s in samples)
    with pytest.raises(ValueError):
        sample_pixels(samples, [1], n=10)  # no rng
