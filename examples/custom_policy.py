"""A user's own avoidance policy, registered from a script without editing the package.

    python examples/custom_policy.py [--duration S]

"cautious_ascend": the rotorcraft's ascend rule, but it also climbs while ANY bin (not only the centre
ones) holds more than `any_bin_px` pixels. That is its own setting: the class declares a settings_model,
the experiment gives the values under `ssa.settings:` (here `--set ssa.settings.any_bin_px=15`), they are
checked at load (a bad value names the file and `ssa.settings.any_bin_px`) and the policy reads them as
`self.settings`. Flies the complex path with it and prints the summary line.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from pydantic import Field  # noqa: E402

from ssa_sim.config import StrictModel  # noqa: E402
from ssa_sim.policies.ascend import AscendPolicy, Decision  # noqa: E402
from ssa_sim.policies.base import FrameInput, FrameOutcome  # noqa: E402
from ssa_sim.policies.registry import register_policy  # noqa: E402
from ssa_sim.sim.experiment import load_experiment  # noqa: E402
from ssa_sim.sim.run import run_experiment  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


class CautiousSettings(StrictModel):
    """`ssa.settings:` of cautious_ascend."""

    any_bin_px: float = Field(30.0, gt=0.0)  # climb while any bin's filtered count exceeds this


class CautiousAscend(AscendPolicy):
    name = "cautious_ascend"
    settings_model = CautiousSettings

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        out = super().on_frame(frame)
        if frame.armed and not out.climbing and frame.detection.s_b_max_any > self.settings.any_bin_px:
            self._decision = Decision(True, "any_bin")
            out.climbing = True
        return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    register_policy(CautiousAscend.name, CautiousAscend)
    cfg = load_experiment(ROOT / "experiments" / "complex_path.yaml",
                          [f"ssa.policy={CautiousAscend.name}", "ssa.settings.any_bin_px=15",
                           f"duration_s={args.duration}"])  # fmt: skip
    with tempfile.TemporaryDirectory() as d:
        s = run_experiment(cfg, Path(d) / "run", progress=False)
    print(
        f"policy {s['policy']}: {s['crashes']} crashes, height {s['height_mean_m']:.1f} m, {s['climbs']} climbs"
    )


if __name__ == "__main__":
    main()
