"""Default presets of an experiment (`defaults: flown | paper`): what a key left out of the file means.

`paper` is the paper's literal model (the field defaults of the config models). `flown`, the default,
adds the vehicle kind's flown defaults (its VehicleSpec.flown_defaults: the settings the paper-table
runs validated in the loop, docs/defaults.md gives the run behind each value), so an experiment of only `world:`, `mission:` and `vehicle:` flies as the
shipped ones do. The file's own keys, its `base:` and `--set` always win over a preset.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ssa_sim.config import deep_merge
from ssa_sim.errors import ConfigError
from ssa_sim.vehicles.registry import VEHICLES

PRESET_NAMES = ("flown", "paper")
DEFAULT_PRESET = "flown"


def preset_values(name: str, vehicle_kind: str) -> dict[str, Any]:
    """The keys preset `name` fills in for `vehicle_kind` (a kind without flown values gets none)."""
    spec = VEHICLES.get(vehicle_kind)
    if name == "paper" or spec is None:
        return {}
    return spec.flown_defaults


def apply_defaults(data: dict, source: str | Path) -> dict:
    """`data` (shorthands expanded, mission not yet resolved) over its preset's values."""
    name = data.get("defaults", DEFAULT_PRESET)
    if name not in PRESET_NAMES:
        raise ConfigError(
            source, "defaults", f"unknown preset {name!r} (one of {', '.join(PRESET_NAMES)})"[:200]
        )
    vehicle = data.get("vehicle")
    kind = vehicle.get("kind") if isinstance(vehicle, dict) else None
    values = preset_values(name, kind) if isinstance(kind, str) else {}
    if not values:
        return {**data, "defaults": name}
    mission = data.get("mission")
    if isinstance(mission, str):
        mission = {"preset": mission}
    # A mission given as a mapping takes the preset's mission keys under its own; anything else is left
    # for resolve_mission_data to refuse with its own message.
    merged = deep_merge(values, {k: v for k, v in data.items() if k != "mission"})
    if isinstance(mission, dict):
        merged["mission"] = deep_merge(values.get("mission", {}), mission)
    elif "mission" in data:
        merged["mission"] = data["mission"]
    else:
        merged.pop("mission", None)
    merged["defaults"] = name
    return merged
