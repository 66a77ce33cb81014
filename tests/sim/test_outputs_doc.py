"""docs/outputs.md names every trajectory column, event kind and summary key a run writes (issue 30,
item 8), and a policy records only the events it declares."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ssa_sim.policies.base import AvoidancePolicy, FrameOutcome, PolicyContext
from ssa_sim.policies.registry import registered_policies
from ssa_sim.sim.experiment import load_experiment
from ssa_sim.sim.recorder import CORE_EVENTS, CORE_HEAD, CORE_TAIL, EVENT_COLUMNS
from ssa_sim.sim.run import run_experiment

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "experiments"


def _documented() -> set[str]:
    """Every `name` in the first cell of a table row of docs/outputs.md."""
    names: set[str] = set()
    for line in (ROOT / "docs" / "outputs.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("| `"):
            names |= set(re.findall(r"`([a-z_0-9]+)`", line.split("|")[1]))
    return names


def test_every_column_and_event_is_documented():
    doc = _documented()
    policies = registered_policies().values()
    columns = {*CORE_HEAD, *CORE_TAIL, *EVENT_COLUMNS} | {
        c.name for p in policies for c in p.telemetry_columns
    }
    events = set(CORE_EVENTS) | {k for p in policies for k in p.event_kinds}
    assert columns - doc == set()
    assert events - doc == set()


@pytest.mark.parametrize(
    "exp",
    ["simple_path.yaml", "simple_path_fixed_wing.yaml", "avoidance/simple_path_ascend_or_deviate.yaml",
     "avoidance/simple_path_envelope.yaml"],
)  # fmt: skip
def test_every_summary_key_is_documented(exp, tmp_path):
    cfg = load_experiment(EXP / exp, ["duration_s=1", "output.plots=false"])
    summary = run_experiment(cfg, tmp_path / "run", progress=False)
    assert set(summary) - _documented() == set()


def test_a_policy_records_only_declared_events():
    seen = []

    class Quiet(AvoidancePolicy):
        name = "quiet"

        def on_frame(self, frame):
            self.ctx.emit(frame.time_s, "fireworks", None, "")
            return FrameOutcome()

    ctx = PolicyContext(load_experiment(EXP / "simple_path.yaml"), None, None, None, None, 1 / 30,
                        lambda *ev: seen.append(ev))  # fmt: skip
    policy = Quiet(ctx)
    policy.ctx.emit(0.0, "climb_start", None, "")  # declared by every policy
    with pytest.raises(ValueError, match="undeclared event 'fireworks'"):
        policy.on_frame(type("F", (), {"time_s": 0.0})())
    assert [e[1] for e in seen] == ["climb_start"]
