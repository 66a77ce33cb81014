"""Fuzz the vision inputs: tree model JSON files (load_tree, what `--trees` / `export-c --tree` read),
mask folders as `eval-seg --data` reads them (list_mask_folder + read_pair), and the train-tree config."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from fuzz_helpers import ROOT, check_boundary, dump_json, dump_yaml, examples, mutated, raw_texts
from hypothesis import given, settings
from hypothesis import strategies as st

from ssa_sim.vision.datasets import list_mask_folder, read_pair
from ssa_sim.vision.training.config import load_config
from ssa_sim.vision.trees.model_file import load_tree

MODELS = ROOT / "ssa_sim" / "vision" / "models"
TREES = {n: json.loads((MODELS / f"{n}.json").read_text()) for n in ("hsv_tree", "bf_tree")}
TRAIN_CFG = yaml.safe_load((ROOT / "experiments" / "segmentation" / "train_trees.yaml").read_text())


def _tree(d: Path, text: str) -> str:
    f = d / "tree.json"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return check_boundary("model JSON", lambda: load_tree(f), f, workdir=d)


def test_shipped_trees_load(tmp_path):
    for doc in TREES.values():
        assert _tree(tmp_path, dump_json(doc)) == "ok"


@settings(max_examples=examples(250))
@given(data=st.data(), name=st.sampled_from(sorted(TREES)))
def test_mutated_tree_json(tmp_path_factory, data, name):
    doc = data.draw(mutated(TREES[name], max_mutations=2))
    _tree(tmp_path_factory.mktemp("t"), dump_json(doc))


@pytest.mark.parametrize("bad", [[], {"a": 1}])
def test_non_string_feature_name(tmp_path, bad):
    doc = json.loads(json.dumps(TREES["hsv_tree"]))
    doc["feature_names"][0] = bad
    assert _tree(tmp_path, dump_json(doc)) == "rejected"


@settings(max_examples=examples(40))
@given(text=raw_texts())
def test_broken_tree_file(tmp_path_factory, text):
    _tree(tmp_path_factory.mktemp("t"), text)


# ---- mask folders ---------------------------------------------------------------------------------------
def _png(arr: np.ndarray) -> bytes:
    ok, buf = cv2.imencode(".png", arr)
    assert ok
    return buf.tobytes()


@st.composite
def image_file(draw) -> bytes:
    kind = draw(st.sampled_from(["rgb", "rgb", "grey", "rgba", "bytes", "empty", "jpeg_header"]))
    h, w = draw(st.integers(1, 40)), draw(st.integers(1, 40))
    if kind == "rgb":
        return _png(np.full((h, w, 3), draw(st.integers(0, 255)), np.uint8))
    if kind == "grey":
        return _png(np.full((h, w), 200, np.uint8))
    if kind == "rgba":
        return _png(np.zeros((h, w, 4), np.uint8))
    if kind == "bytes":
        return draw(st.binary(max_size=64))
    if kind == "jpeg_header":
        return b"\xff\xd8\xff\xe0" + draw(st.binary(max_size=32))
    return b""


@st.composite
def mask_file(draw, shape: tuple[int, int]) -> bytes:
    kind = draw(
        st.sampled_from(["good", "good", "values", "rgb_grey", "rgb_colour", "size", "16bit", "bytes"])
    )
    h, w = shape
    if kind == "good":
        return _png(np.where(np.arange(h * w).reshape(h, w) % 3 == 0, 255, 0).astype(np.uint8))
    if kind == "values":
        return _png(np.full((h, w), draw(st.integers(0, 255)), np.uint8))
    if kind == "rgb_grey":
        return _png(np.full((h, w, 3), 128, np.uint8))
    if kind == "rgb_colour":
        m = np.zeros((h, w, 3), np.uint8)
        m[..., 0] = 255
        return _png(m)
    if kind == "size":
        return _png(np.zeros((h + 1, w + 2), np.uint8))
    if kind == "16bit":
        return _png(np.zeros((h, w), np.uint16))
    return draw(st.binary(max_size=64))


@st.composite
def mask_folder(draw) -> list[tuple[str, bytes | None, bytes | None, str]]:
    """[(stem, image bytes, mask bytes or None for a missing mask, image extension)]"""
    n = draw(st.integers(0, 4))
    out = []
    for i in range(n):
        img = draw(image_file())
        arr = cv2.imdecode(np.frombuffer(img, np.uint8), cv2.IMREAD_COLOR) if img else None
        shape = arr.shape[:2] if arr is not None else (draw(st.integers(1, 20)), draw(st.integers(1, 20)))
        mask = (
            draw(st.one_of(st.none(), mask_file(shape)))
            if draw(st.integers(0, 5)) == 0
            else draw(mask_file(shape))
        )
        out.append((f"img{i}", img, mask, draw(st.sampled_from([".png", ".jpg", ".JPEG", ".txt"]))))
    return out


def _eval_seg_inputs(folder: Path, size) -> None:
    for name, ip, mp in list_mask_folder(folder):
        read_pair(name, ip, mp, size)


@settings(max_examples=examples(200))
@given(
    files=mask_folder(),
    layout=st.sampled_from(["ok", "ok", "ok", "no_masks", "no_images", "file"]),
    size=st.sampled_from([None, 120, 3, 7]),
)
def test_mask_folder(tmp_path_factory, files, layout, size):
    d = tmp_path_factory.mktemp("m")
    data = d / "data"
    if layout == "file":
        data.write_bytes(b"x")
    else:
        if layout != "no_images":
            (data / "images").mkdir(parents=True)
        if layout != "no_masks":
            (data / "masks").mkdir(parents=True)
        for stem, img, mask, ext in files:
            if (data / "images").is_dir():
                (data / "images" / f"{stem}{ext}").write_bytes(img)
            if mask is not None and (data / "masks").is_dir():
                (data / "masks" / f"{stem}.png").write_bytes(mask)
    # The error names the folder or the very image / mask file (the file is the field here).
    check_boundary("image folders", lambda: _eval_seg_inputs(data, size), data, workdir=d, need_field=False)


# ---- train-tree config ----------------------------------------------------------------------------------
@settings(max_examples=examples(150))
@given(doc=mutated(TRAIN_CFG))
def test_mutated_train_config(tmp_path_factory, doc):
    d = tmp_path_factory.mktemp("c")
    f = d / "train.yaml"
    f.write_text(dump_yaml(doc), encoding="utf-8")
    check_boundary("train-tree config", lambda: load_config(f), f, workdir=d)
