"""Default presets of an experiment (`defaults: flown | paper`): what a key left out of the file means.

`paper` is the paper's literal model (the field defaults of the config models). `flown`, the default,
adds per vehicle kind the settings the paper-table runs validated in the loop (docs/defaults.md gives
the run behind each value), so an experiment of only `world:`, `mission:` and `vehicle:` flies as the
shipped ones do. The file's own keys, its `base:` and `--set` always win over a preset.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ssa_sim.errors import ConfigError

PRESET_NAMES = ("flown", "paper")
DEFAULT_PRESET = "flown"

_FLOWN: dict[str, dict[str, Any]] = {
    "helicopter": {
        "duration_s": 3600.0,
        # clearance 4 m, not the paper-table files' 2 m: those fly a bias-free GPS, the default GPS
        # wanders ~2 m (1 sigma) in height, and a top just cleared is then clipped (docs/defaults.md).
        "ssa": {"filter_tau_s": 1.0, "filter_rise_tau_s": 0.2, "tau_b_px": 15.0, "clearance_m": 4.0},
        "camera": {"offset_body_m": [0.15, 0.0, 0.45]},
    },
    "fixed_wing": {
        "duration_s": 3600.0,
        "cruise_speed_mps": 12.0,
        "vehicle": {"params": {"autopilot": {"altitude": {"descent_max_mps": 0.5}}}},
        "mission": {"settle": False, "reach_radius_m": 30.0},
        "ssa": {
            "fixed_wing": {
                "raise_mode": "to_aircraft_height",
                "raise_min_lead_m": 10.0,
                "raise_lead_max_m": 20.0,
                "attitude_settle_s": 1.0,
            }
        },
    },
}


def preset_values(name: str, vehicle_kind: str) -> dict[str, Any]:
    """The keys preset `name` fills in for `vehicle_kind` (a kind without flown values gets none)."""
    if name == "paper":
        return {}
    return _FLOWN.get(vehicle_kind, {})


def apply_defaults(data: dict, source: str | Path) -> dict:
    """`data` (shorthands expanded, mission not yet resolved) over its preset's values."""
    from ssa_sim.config import deep_merge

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
