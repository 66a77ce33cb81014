"""Labelled sky images: mask folders, LabelMe annotations, the paper's pre-processing, splits, sampling.

Mask convention everywhere: uint8, 255 = sky, 0 = not sky, 128 = ignore (unlabelled / outside the image
after augmentation); ignored pixels are never trained on nor scored.

Mask folder layout: ``DIR/images/NAME.jpg|jpeg|png`` with ``DIR/masks/NAME.png`` (same NAME, same size).
Pre-processing (paper section 3.1, LabelMe's ``LMimresizecrop.m``): scale so that the shorter side is
`size` (new sides = round(side * scale), halves rounded up), then take the centred size x size crop with
offset floor((n - size) / 2). Images are resized with cv2.INTER_AREA when shrinking (an antialiased
resampling, as MATLAB's imresize) and INTER_LINEAR when enlarging; masks with INTER_NEAREST_EXACT.
"""

from __future__ import annotations

import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from ssa_sim.errors import InputError
from ssa_sim.vision.features.compute import compute_features

log = logging.getLogger(__name__)

SKY, NOT_SKY, IGNORE = 255, 0, 128
MASK_VALUES = (NOT_SKY, IGNORE, SKY)
IMAGE_EXTS = (".jpg", ".jpeg", ".png")
PAPER_SIZE = 120

# A leakage-free regrouping of the shared CamVid copy by sequence: its own train/val/test folders share
# sequences (0016E5 in train and val, 0001TP in train and test), consecutive video frames of which are
# near-duplicates. Here whole sequences go to one split.
CAMVID_PREFIX_SPLIT: dict[str, tuple[str, ...]] = {
    "train": ("0006R0", "0016E5"),
    "test": ("0001TP", "Seq05VD"),
}


class DatasetError(InputError):
    """An unreadable or inconsistent image, mask or annotation file."""


@dataclass(frozen=True, eq=False)
class LabelledImage:
    """One photograph and its sky mask.

    rgb: (H, W, 3) uint8 RGB. mask: (H, W) uint8 in {0, 128, 255}. name: file stem. source: image path.
    """

    name: str
    rgb: np.ndarray
    mask: np.ndarray
    source: str = ""

    @property
    def sky_fraction(self) -> float:
        """Fraction of the labelled (non-128) pixels that are sky; 0 if nothing is labelled."""
        labelled = np.count_nonzero(self.mask != IGNORE)
        return float(np.count_nonzero(self.mask == SKY)) / labelled if labelled else 0.0


# --- files -------------------------------------------------------------------------------------------------


def read_image(path: str | Path) -> np.ndarray:
    """An image file as (H, W, 3) uint8 RGB; DatasetError naming the file if it cannot be read."""
    path = Path(path)
    data = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if data is None:
        raise DatasetError(path, None, "cannot read image (missing, unreadable or not an image)")
    return cv2.cvtColor(data, cv2.COLOR_BGR2RGB)


def check_mask(mask: np.ndarray, source: str | Path | None = None) -> np.ndarray:
    """Validate a (H, W) uint8 mask with values in {0, 128, 255}; returns it."""
    if mask.dtype != np.uint8 or mask.ndim != 2:
        raise DatasetError(
            source, None, f"mask must be a 2-D uint8 array, got shape {mask.shape} {mask.dtype}"
        )
    bad = np.setdiff1d(np.unique(mask), MASK_VALUES)
    if bad.size:
        raise DatasetError(source, None, f"mask values must be 0, 128 or 255; found {bad[:8].tolist()}")
    return mask


def read_mask(path: str | Path) -> np.ndarray:
    """A mask PNG as (H, W) uint8 in {0, 128, 255} (a 3-channel file must have equal channels)."""
    path = Path(path)
    data = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if data is None:
        raise DatasetError(path, None, "cannot read mask (missing, unreadable or not an image)")
    if data.ndim == 3:
        if data.shape[2] == 4:
            data = data[:, :, :3]
        if not (
            np.array_equal(data[:, :, 0], data[:, :, 1]) and np.array_equal(data[:, :, 0], data[:, :, 2])
        ):
            raise DatasetError(path, None, "mask must be grey (one channel, or equal channels)")
        data = np.ascontiguousarray(data[:, :, 0])
    if data.dtype != np.uint8:
        raise DatasetError(path, None, f"mask must be 8-bit, got {data.dtype}")
    return check_mask(data, path)


def list_mask_folder(folder: str | Path) -> list[tuple[str, Path, Path]]:
    """(name, image path, mask path) of every image in ``folder/images`` (sorted by name).

    DatasetError if the folder has no images/ or masks/, an image has no mask, or a name is duplicated.
    """
    folder = Path(folder)
    img_dir, mask_dir = folder / "images", folder / "masks"
    for d in (img_dir, mask_dir):
        if not d.is_dir():
            raise DatasetError(
                folder, None, f"expected a mask folder with images/ and masks/; {d.name}/ missing"
            )
    items: dict[str, tuple[str, Path, Path]] = {}
    for p in sorted(img_dir.iterdir()):
        if p.suffix.lower() not in IMAGE_EXTS or p.name.startswith("."):
            continue
        if p.stem in items:
            raise DatasetError(p, None, f"two images named {p.stem!r} in {img_dir}")
        mask = mask_dir / f"{p.stem}.png"
        if not mask.is_file():
            raise DatasetError(p, None, f"no mask {mask}")
        items[p.stem] = (p.stem, p, mask)
    if not items:
        raise DatasetError(img_dir, None, "no .jpg/.jpeg/.png images")
    return list(items.values())


def read_pair(name: str, image_path: Path, mask_path: Path, size: int | None = PAPER_SIZE) -> LabelledImage:
    """Read one image and its mask, check they match, and pre-process to size x size (None: keep)."""
    rgb = read_image(image_path)
    mask = read_mask(mask_path)
    if rgb.shape[:2] != mask.shape:
        raise DatasetError(
            mask_path,
            None,
            f"mask is {mask.shape[1]}x{mask.shape[0]} but image {image_path.name} is "
            f"{rgb.shape[1]}x{rgb.shape[0]}",
        )
    sample = LabelledImage(name, rgb, mask, str(image_path))
    return preprocess(sample, size) if size else sample


def read_mask_folder(
    folder: str | Path, size: int | None = PAPER_SIZE, names: Iterable[str] | None = None
) -> list[LabelledImage]:
    """All (or the named) images of a mask folder, pre-processed to size x size (size=None: as stored)."""
    items = list_mask_folder(folder)
    if names is not None:
        wanted = set(names)
        items = [it for it in items if it[0] in wanted]
    return [read_pair(n, ip, mp, size) for n, ip, mp in items]


# --- LabelMe -----------------------------------------------------------------------------------------------


def _text(elem: ET.Element, tag: str) -> str | None:
    child = elem.find(tag)
    return child.text.strip() if child is not None and child.text is not None else None


def labelme_mask(
    xml_path: str | Path, shape: tuple[int, int] | None = None, label: str = "sky"
) -> np.ndarray:
    """The sky mask (uint8 255 / 0) of a LabelMe XML annotation.

    Every non-deleted object whose name, stripped and lower-cased, equals `label` is filled (polygon
    interior and boundary, cv2.fillPoly on pixel centres). Occlusion: LabelMe draws later objects over
    earlier ones, so a non-sky polygon listed after a sky polygon clears the pixels it covers.
    `shape` (H, W) defaults to the file's <imagesize>; DatasetError if neither is known or the XML is bad.
    """
    xml_path = Path(xml_path)
    try:
        root = ET.parse(xml_path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise DatasetError(xml_path, None, f"cannot parse LabelMe XML: {exc}") from None
    if shape is None:
        size = root.find("imagesize")
        try:
            shape = (int(_text(size, "nrows")), int(_text(size, "ncols")))  # type: ignore[arg-type]
        except (TypeError, ValueError, AttributeError):
            raise DatasetError(xml_path, "imagesize", "no valid <nrows>/<ncols>; pass the image") from None
    mask = np.zeros(shape, np.uint8)
    seen_sky = False
    for i, obj in enumerate(root.iter("object")):
        if (_text(obj, "deleted") or "0") == "1":
            continue
        name = (_text(obj, "name") or "").lower()
        poly = obj.find("polygon")
        if poly is None:
            continue
        try:
            pts = [(float(_text(pt, "x")), float(_text(pt, "y"))) for pt in poly.iter("pt")]  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise DatasetError(xml_path, f"object[{i}].polygon", "point without numeric <x>/<y>") from None
        if len(pts) < 3:
            continue
        contour = np.round(np.array(pts)).astype(np.int32).reshape(-1, 1, 2)
        if name == label:
            cv2.fillPoly(mask, [contour], SKY)
            seen_sky = True
        elif seen_sky:
            cv2.fillPoly(mask, [contour], NOT_SKY)
    return mask


def read_labelme(
    xml_path: str | Path, image_path: str | Path, size: int | None = PAPER_SIZE
) -> LabelledImage:
    """One LabelMe image with the sky mask of its annotation, pre-processed to size x size."""
    rgb = read_image(image_path)
    mask = labelme_mask(xml_path, rgb.shape[:2])
    sample = LabelledImage(Path(image_path).stem, rgb, mask, str(image_path))
    return preprocess(sample, size) if size else sample


def read_labelme_folder(
    annotations: str | Path, images: str | Path, size: int | None = PAPER_SIZE
) -> list[LabelledImage]:
    """Every ``annotations/**/NAME.xml`` with its image ``images/<same relative dir>/<filename>``.

    The image file is the XML's <filename> (falling back to NAME.jpg); XMLs without a sky object are kept
    (they are negatives), ones whose image is missing raise DatasetError.
    """
    annotations, images = Path(annotations), Path(images)
    out = []
    for xml in sorted(annotations.rglob("*.xml")):
        try:
            fname = _text(ET.parse(xml).getroot(), "filename")
        except ET.ParseError as exc:
            raise DatasetError(xml, None, f"cannot parse LabelMe XML: {exc}") from None
        img = images / xml.parent.relative_to(annotations) / (fname or f"{xml.stem}.jpg")
        out.append(read_labelme(xml, img, size))
    return out


# --- pre-processing -------------------------------------------------------------------------------------------


def _round_half_up(x: float) -> int:
    return int(math.floor(x + 0.5))


def resize_crop(img: np.ndarray, size: int = PAPER_SIZE, nearest: bool = False) -> np.ndarray:
    """LMimresizecrop: shorter side to `size`, then the centred size x size crop. nearest for masks."""
    h, w = img.shape[:2]
    scale = max(size / h, size / w)
    nh, nw = max(size, _round_half_up(h * scale)), max(size, _round_half_up(w * scale))
    if (nh, nw) != (h, w):
        if nearest:
            interp = cv2.INTER_NEAREST_EXACT
        else:
            interp = cv2.INTER_AREA if scale < 1.0 else cv2.INTER_LINEAR
        img = cv2.resize(img, (nw, nh), interpolation=interp)
    r0, c0 = (nh - size) // 2, (nw - size) // 2
    return np.ascontiguousarray(img[r0 : r0 + size, c0 : c0 + size])


def preprocess(sample: LabelledImage, size: int = PAPER_SIZE) -> LabelledImage:
    """The paper's pre-processing of an image and its mask (module docstring)."""
    return LabelledImage(
        sample.name,
        resize_crop(sample.rgb, size),
        resize_crop(sample.mask, size, nearest=True),
        sample.source,
    )


# --- splits ---------------------------------------------------------------------------------------------------


def sequence_prefix(name: str) -> str:
    """The video sequence of a CamVid frame name: the part before the first '_' (e.g. '0016E5')."""
    return name.split("_", 1)[0]


def name_group(name: str) -> str:
    """The recording group of an image name, for leakage-free splits: a Horizon-UAV clip (the part before
    '-converted'), a LabelMe folder (before '__'), else the CamVid sequence (sequence_prefix)."""
    if "-converted" in name:
        return name.split("-converted", 1)[0]
    if "__" in name:
        return name.split("__", 1)[0]
    return sequence_prefix(name)


def split_by_prefix(
    names: Sequence[str], assignment: Mapping[str, Sequence[str]] = CAMVID_PREFIX_SPLIT
) -> dict[str, list[str]]:
    """Group names into splits by sequence prefix: {split: [names whose prefix is in assignment[split]]}.

    A prefix may belong to one split only (ValueError otherwise); names of unassigned prefixes are left out
    and logged.
    """
    owner: dict[str, str] = {}
    for split, prefixes in assignment.items():
        for p in prefixes:
            if p in owner:
                raise ValueError(f"prefix {p!r} assigned to both {owner[p]!r} and {split!r}")
            owner[p] = split
    out: dict[str, list[str]] = {s: [] for s in assignment}
    left = set()
    for n in names:
        p = sequence_prefix(n)
        if p in owner:
            out[owner[p]].append(n)
        else:
            left.add(p)
    if left:
        log.info("prefixes not assigned to any split: %s", sorted(left))
    return out


def random_group_split(
    names: Sequence[str], test_fraction: float, rng: np.random.Generator
) -> dict[str, list[str]]:
    """Split names into train/test with whole prefix groups on one side; about test_fraction of the names
    go to test (groups drawn in random order until the fraction is reached)."""
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(sequence_prefix(n), []).append(n)
    keys = sorted(groups)
    order = rng.permutation(len(keys))
    test: list[str] = []
    target = test_fraction * len(names)
    for i in order:
        if len(test) >= target:
            break
        test.extend(groups[keys[i]])
    test_set = set(test)
    return {"train": [n for n in names if n not in test_set], "test": [n for n in names if n in test_set]}


def prefix_overlap(folders: Mapping[str, str | Path]) -> dict[tuple[str, str], list[str]]:
    """Sequence prefixes shared by pairs of mask folders ({(a, b): [prefixes]}, only non-empty pairs)."""
    prefixes = {k: {sequence_prefix(n) for n, _, _ in list_mask_folder(f)} for k, f in folders.items()}
    keys = list(prefixes)
    out = {}
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            common = sorted(prefixes[a] & prefixes[b])
            if common:
                out[(a, b)] = common
    return out


# --- pixel sampling --------------------------------------------------------------------------------------------


def sample_pixels(
    samples: Sequence[LabelledImage],
    ids: Sequence[int],
    n: int = 250_000,
    rng: np.random.Generator | None = None,
    progress: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """n pixels drawn uniformly without replacement among all labelled (non-128) pixels of all images.

    Returns X (n, len(ids)) float32 features (computed on each whole image, so patch and percentile
    features see the full context) and y (n,) uint8, 1 = sky, 0 = not sky. Rows are ordered by image and
    pixel index (shuffle before any order-dependent use). With fewer than n labelled pixels, all are taken.
    The same rng state gives the same result. progress: show a tqdm bar over the images.
    """
    if rng is None:
        raise ValueError(
            "sample_pixels needs an explicit rng (e.g. ssa_sim.rng.child_rng(seed, 'vision.sample'))"
        )
    valid = [np.flatnonzero(s.mask.ravel() != IGNORE) for s in samples]
    counts = np.array([v.size for v in valid], dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        raise ValueError("no labelled pixels to sample")
    take = min(int(n), total)
    if take < n:
        log.warning("only %d labelled pixels, fewer than the %d asked for: taking all", total, n)
    picks = np.sort(rng.choice(total, size=take, replace=False)) if take < total else np.arange(total)
    bounds = np.concatenate([[0], np.cumsum(counts)])
    X = np.empty((take, len(ids)), np.float32)
    y = np.empty(take, np.uint8)
    starts = np.searchsorted(picks, bounds[:-1], side="left")
    ends = np.searchsorted(picks, bounds[1:], side="left")
    for i, s in enumerate(tqdm(samples, desc="sampling pixels", unit="img", disable=not progress)):
        a, b = int(starts[i]), int(ends[i])
        if a == b:
            continue
        flat_idx = valid[i][picks[a:b] - bounds[i]]
        feats = compute_features(s.rgb, ids).reshape(-1, len(ids))
        X[a:b] = feats[flat_idx]
        y[a:b] = s.mask.ravel()[flat_idx] == SKY
    return X, y
