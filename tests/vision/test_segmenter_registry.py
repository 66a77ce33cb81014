"""The segmenter registry: every registered name on both backends segments a frame; the C build agrees
with numpy bit for bit; unknown names are refused naming the field."""

from types import SimpleNamespace

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.vision.registry import SEGMENTERS, SegmenterConfig, check_segmenter, make_segmenter
from ssa_sim.vision.segmenter import ALIASES

NAMES = sorted(n for n in SEGMENTERS if n not in ALIASES)


def frame(seed=0):
    rng = np.random.default_rng(seed)
    rgb = np.empty((120, 160, 3), np.uint8)
    rgb[:60] = (90, 140, 220)  # a blue sky over
    rgb[60:] = (70, 90, 60)  # green-grey ground
    rgb[:] = np.clip(rgb + rng.integers(-20, 20, rgb.shape), 0, 255).astype(np.uint8)
    sky = np.zeros((120, 160), bool)
    sky[:60] = True
    return SimpleNamespace(rgb=rgb, sky_mask=sky)


@pytest.mark.parametrize("name", NAMES)
def test_every_segmenter_on_every_backend(name):
    f = frame()
    out = {}
    for backend in ("numpy", "c"):
        seg = make_segmenter(SegmenterConfig(name=name, backend=backend))
        sky, unc = seg.segment_frame(f)
        assert sky.shape == (120, 160) and sky.dtype == bool
        assert unc is None or (unc.shape == (120, 160) and unc.dtype == np.float32)
        out[backend] = (sky, unc)
    np.testing.assert_array_equal(out["numpy"][0], out["c"][0])
    if out["numpy"][1] is not None:
        np.testing.assert_array_equal(out["numpy"][1], out["c"][1])


def test_ground_truth_is_the_renderers_mask():
    f = frame()
    sky, unc = make_segmenter("ground_truth").segment_frame(f)
    assert sky is f.sky_mask and unc is None


def test_unknown_name_is_refused():
    with pytest.raises(ConfigError) as e:
        check_segmenter(SegmenterConfig(name="nope"), "exp.yaml")
    assert e.value.field == "segmenter" and "bf_tree" in str(e.value)
