"""Command-line overrides of an experiment: "dotted.key=value", the value parsed as YAML, the key checked
against the experiment's model tree before anything runs."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import yaml
from pydantic import BaseModel

from ssa_sim.config import did_you_mean, model_in
from ssa_sim.errors import ConfigError


# ---- overrides -------------------------------------------------------------------------------------
def parse_override(text: str) -> tuple[list[str], Any]:
    """'ssa.tau_b=40' -> (['ssa', 'tau_b'], 40); the value is parsed as YAML."""
    if "=" not in text:
        raise ConfigError("--set", text, "expected key=value")
    key, _, raw = text.partition("=")
    key = key.strip()
    parts = key.split(".")
    if not key or any(not p for p in parts):
        raise ConfigError("--set", text, "expected dotted.key=value")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError:
        raise ConfigError("--set", key, f"cannot parse value {raw!r}") from None
    return parts, value


def _check_key_path(parts: list[str], model: type[BaseModel] | None) -> None:
    """Walk the model classes along `parts`; an unknown key raises ConfigError naming the key path."""
    for depth, part in enumerate(parts):
        dotted = ".".join(parts[: depth + 1])
        if model is None:
            return  # inside a free-form mapping (vehicle_params) or a list: anything goes
        if part not in model.model_fields:
            raise ConfigError("--set", dotted, "unknown key" + did_you_mean(model, part))
        model = model_in(model.model_fields[part].annotation)


def blame_overrides(exc: ConfigError, overrides: Sequence[str]) -> ConfigError:
    """`exc` (raised validating the merged experiment) re-addressed to `--set KEY=VALUE` when the field it
    names was set on the command line, not in the file."""
    field = exc.field or ""
    for text in reversed(overrides):  # the last --set of a key is the one that counts
        key = text.partition("=")[0].strip()
        if key and (field == key or field.startswith(key + ".") or field.startswith(key + "[")):
            return ConfigError(f"--set {text}", field, exc.message)
    return exc


# Top-level keys that may be written as a plain string: `mission: simple`, `vehicle: KIND`.
SHORTHANDS = {"mission": "preset", "vehicle": "kind", "segmenter": "name"}


def apply_overrides(data: dict, overrides: Sequence[str], model: type[BaseModel]) -> dict:
    """Return a copy of `data` with each 'dotted.key=value' applied (nested mappings created); a key
    that `model` (the experiment schema) does not have is refused."""
    data = json.loads(json.dumps(data, default=str)) if data else {}
    for text in overrides:
        parts, value = parse_override(text)
        _check_key_path(parts, model)
        node = data
        for part in parts[:-1]:
            if node is data and isinstance(node.get(part), str) and part in SHORTHANDS:
                node[part] = {SHORTHANDS[part]: node[part]}
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[parts[-1]] = value
    return data
