"""`ssa.policy: ascend_or_deviate` — the paper's arbitration (section 4.1's future work, issue 13): the
rotorcraft climbs when obstacles fill many directions and deviates when only its path is blocked.

It is deviate (policies/deviate.py, its settings the `ssa.deviate:` block) whose steering is arbitrated by
the ascend-only rule on the blocking threshold: a climb runs until the rule ends it.
"""

from __future__ import annotations

from ssa_sim.policies.ascend import Decision
from ssa_sim.policies.base import FrameInput
from ssa_sim.policies.deviate import CLIMB, GOAL, SEARCH, DeviatePolicy


class AscendOrDeviatePolicy(DeviatePolicy):
    """The paper's arbitration: climb when obstacles fill many directions, deviate when only the path is
    blocked."""

    name = "ascend_or_deviate"
    climbs = True

    def _arbitrate(self, frame: FrameInput, d: Decision, mode: str) -> str:
        if not d.ascend:
            return mode if mode != SEARCH else GOAL  # below the ascend thresholds: nothing urgent ahead
        if self.mode == CLIMB:
            return CLIMB  # a climb runs until the rule ends it (no switch to a deviation half-way up)
        many = self._blocked_fraction >= self.dcfg.many_fraction or self._no_free
        return CLIMB if many or mode == SEARCH else mode
