"""A user's own avoidance policy, registered from a script without editing the package.

    python examples/custom_policy.py [--duration S]

"cautious_ascend": the rotorcraft's ascend rule, but it also climbs while ANY bin (not only the centre
ones) holds more than tau_b pixels. Flies the complex path with it and prints the summary line.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from ssa_sim.policies.ascend import (
    AscendPolicy,  # noqa: E402
    Decision,  # noqa: E402
)
from ssa_sim.policies.base import FrameInput, FrameOutcome  # noqa: E402
from ssa_sim.policies.registry import register_policy  # noqa: E402
from ssa_sim.sim.experiment import load_experiment  # noqa: E402
from ssa_sim.sim.run import run_experiment  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


class CautiousAscend(AscendPolicy):
    name = "cautious_ascend"

    def on_frame(self, frame: FrameInput) -> FrameOutcome:
        out = super().on_frame(frame)
        if frame.armed and not out.climbing and frame.detection.s_b_max_any > self.ctx.cfg.ssa.tau_b_px:
            self._decision = Decision(True, "any_bin")
            out.climbing = True
        return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    register_policy(CautiousAscend.name, CautiousAscend)
    cfg = load_experiment(ROOT / "experiments" / "complex_path.yaml",
                          [f"ssa.policy={CautiousAscend.name}", f"duration_s={args.duration}"])  # fmt: skip
    with tempfile.TemporaryDirectory() as d:
        s = run_experiment(cfg, Path(d) / "run", progress=False)
    print(
        f"policy {s['policy']}: {s['crashes']} crashes, height {s['height_mean_m']:.1f} m, {s['climbs']} climbs"
    )


if __name__ == "__main__":
    main()
