"""A user's own sky segmenter, registered from a script without editing the package.

    python examples/custom_segmenter.py [--duration S]

It classifies a pixel as sky when its blue channel is brighter than the frame's Otsu threshold on blue
(OpenCV finds the threshold) plus `bias` grey levels. That is its own setting: the entry declares a
settings_model, the experiment gives the value under `segmenter.settings:` (here
`--set segmenter.settings.bias=5`), it is checked at load (a bad value names the file and
`segmenter.settings.bias`) and the factory receives it as `settings=`. Flies the simple path with it and
prints the summary line.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from pydantic import Field  # noqa: E402

from ssa_sim.config import StrictModel  # noqa: E402
from ssa_sim.sim.experiment import load_experiment  # noqa: E402
from ssa_sim.sim.run import run_experiment  # noqa: E402
from ssa_sim.vision.registry import register_segmenter  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


class OtsuBlueSettings(StrictModel):
    """`segmenter.settings:` of otsu_blue_example."""

    bias: float = Field(0.0, ge=-255.0, le=255.0)  # grey levels added to the Otsu threshold (> 0: less sky)


class OtsuBlue:
    name = "otsu_blue_example"

    def __init__(self, settings: OtsuBlueSettings):
        self.bias = settings.bias

    def segment_frame(self, frame):
        blue = np.ascontiguousarray(frame.rgb[:, :, 2])
        threshold, _ = cv2.threshold(blue, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
        return blue > threshold + self.bias, None  # no leaf uncertainty: the uncertainty limit never refuses


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    register_segmenter(OtsuBlue.name, lambda cfg, settings: OtsuBlue(settings), OtsuBlueSettings)
    cfg = load_experiment(ROOT / "experiments" / "simple_path.yaml",
                          [f"segmenter.name={OtsuBlue.name}", "segmenter.settings.bias=5",
                           f"duration_s={args.duration}"])  # fmt: skip
    with tempfile.TemporaryDirectory() as d:
        s = run_experiment(cfg, Path(d) / "run", progress=False)
    print(
        f"segmenter {s['segmenter']}: {s['crashes']} crashes, height {s['height_mean_m']:.1f} m, "
        f"{s['camera_frames']} frames"
    )


if __name__ == "__main__":
    main()
