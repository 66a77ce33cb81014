"""The experiment's `ssa:` block: the perception's settings, the policy and the policies' settings.

    ssa:
      n_bins: 10             # perception (ssa_sim.perception.config.PerceptionConfig)
      policy: ascend         # a name of ssa_sim.policies.registry.POLICIES; none: the vehicle's default
      clearance_m: 2.0       # the rotorcraft climb rule (ascend, deviate, ascend_or_deviate)
      fixed_wing: {...}      # raise_waypoint and envelope (FixedWingConfig, policies/raise_waypoint.py)
      deviate: {...}         # deviate and ascend_or_deviate (DeviateConfig, policies/deviate.py)
      envelope: {...}        # envelope (EnvelopeConfig, policies/envelope.py)
      settings: {...}        # a plug-in policy's own settings, checked at load against its settings_model

Angles are in degrees here (what a user writes); the `*_rad` properties convert them once.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import Field, field_validator, model_validator

from ssa_sim.perception.config import PerceptionConfig
from ssa_sim.policies.deviate import DeviateConfig
from ssa_sim.policies.envelope import EnvelopeConfig
from ssa_sim.policies.raise_waypoint import FixedWingConfig


class SsaConfig(PerceptionConfig):
    """Perception (bins, filter, thresholds) and the avoidance policy's settings."""

    # An avoidance policy of ssa_sim.policies.registry.POLICIES (ascend, raise_waypoint, ...); None = the
    # vehicle's default (its VehicleSpec.default_policy).
    policy: str | None = None
    no_state_gate_deg: float = Field(3.0, gt=0.0, le=90.0)
    # Refuse a climb when the expected fraction of misclassified obstacle pixels among the triggering
    # mass (summed leaf uncertainty / obstacle pixel count) exceeds this; None = never refuse. With the
    # segmenter's leaf uncertainty (minority-class proportion, <= 0.5) a limit >= 0.5 never refuses.
    uncertainty_limit: float | None = Field(0.4, gt=0.0, le=1.0)
    # True: the limit only refuses to START a climb; a climb begun on a confident detection goes on while
    # the detection stays above the thresholds, however uncertain (safety first). False: it also ends climbs.
    uncertainty_starts_only: bool = True
    climb_rate_mps: float = Field(1.0, gt=0.0)
    slow_speed_mps: float = Field(0.2, ge=0.0)  # rotorcraft horizontal speed while ascending
    # Rotorcraft: after a climb the held height is the height the climb reached PLUS this margin, and the
    # vehicle stays at the slow speed until it is within `clearance_tolerance_m` of it. The climb ends when
    # the obstacle top sinks below the horizon, i.e. at the camera's height; without a margin the body
    # (radius ~0.45 m) and the GPS height error (~1 m) leave it touching roofs and chimney tops.
    clearance_m: float = Field(0.0, ge=0.0)
    clearance_tolerance_m: float = Field(0.3, gt=0.0)
    # Rotorcraft hysteresis: once climbing, keep climbing while a centre S_b > f tau_b (f =
    # climb_stop_fraction; the S_all rule has none). 1 = the paper's rule (stop below the thresholds). A
    # far, narrow obstacle falls below tau_b while its top is still metres above the camera (a 3.5 m chimney
    # at 100 m: tau_b = 15 px is ~4 m above); f < 1 climbs on until the top is close to the horizon.
    climb_stop_fraction: float = Field(1.0, gt=0.0, le=1.0)
    fixed_wing: FixedWingConfig = FixedWingConfig()
    deviate: DeviateConfig = DeviateConfig()
    envelope: EnvelopeConfig = EnvelopeConfig()
    # A plug-in policy's own settings (its class's settings_model), validated at load by
    # ssa_sim.sim.experiment, which puts the parsed model here; None: the policy takes its defaults.
    settings: Any = None

    @field_validator("settings", mode="before")
    @classmethod
    def _settings_mapping(cls, v: Any) -> Any:
        if v is not None and not isinstance(v, dict) and not hasattr(v, "model_dump"):
            raise ValueError(f"expected a mapping, got {type(v).__name__}")
        return v

    @model_validator(mode="after")
    def _check_link(self) -> SsaConfig:
        if self.fixed_wing.link == "two_way" and not self.use_state:
            raise ValueError(
                "fixed_wing.link two_way sends the attitude to the camera: set condition: with_state"
            )
        return self

    @property
    def no_state_gate_rad(self) -> float:
        return math.radians(self.no_state_gate_deg)
