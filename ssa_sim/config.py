"""Shared machinery to load YAML files into typed, frozen pydantic models at the boundary.

Each subpackage owns its own models (world/schema.py, vehicles/..., sim/experiment.py); they subclass
`StrictModel` and are parsed with `parse_model`, which turns any validation problem into one
`ConfigError` line naming the file and the field.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from ssa_sim.errors import ConfigError

# The checkout's root: shipped worlds, experiments and aircraft are found relative to it.
PROJECT_ROOT = Path(__file__).resolve().parents[1]

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are errors, instances are immutable, and no float field
    accepts inf or nan (`.inf` in a file is a typo or a trap, never a physical value)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def load_yaml(path: str | Path) -> Any:
    """Read a YAML file; a missing file or a YAML syntax error raises ConfigError."""
    path = Path(path)
    try:
        found = path.is_file()
    except (OSError, ValueError) as exc:  # a name too long for the OS, a NUL byte
        raise ConfigError(
            str(path)[:200], None, f"not a usable file name ({exc.__class__.__name__})"
        ) from None
    if not found:
        raise ConfigError(path, None, "file not found")
    try:
        with path.open("r", encoding="utf-8") as f:
            return yaml.safe_load(f)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(path, where, f"invalid YAML: {problem}") from None
    except UnicodeDecodeError:
        raise ConfigError(path, None, "not a UTF-8 text file") from None


def field_path(loc: tuple[Any, ...]) -> str:
    """Turn a pydantic error location ('boxes', 3, 'height') into 'boxes[3].height'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def parse_model(model_cls: type[M], data: Any, source: str | Path, prefix: str = "") -> M:
    """Validate `data` against `model_cls`; the first error becomes a ConfigError naming the field."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(source, prefix or None, f"expected a mapping, got {type(data).__name__}")
    try:
        return model_cls.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = field_path(tuple(err.get("loc", ())))
        if prefix:
            loc = f"{prefix}.{loc}" if loc != "(top level)" else prefix
        msg = err.get("msg", "invalid value")
        if err.get("type") == "extra_forbidden":
            msg = "unknown key"
        elif err.get("type") == "missing":
            msg = "required key is missing"
        elif err.get("type") == "union_tag_invalid":  # a tagged union's `kind:` names no member
            ctx = err.get("ctx") or {}
            loc = f"{loc}.kind" if loc != "(top level)" else "kind"
            msg = f"unknown kind {ctx.get('tag')!r} (one of {ctx.get('expected_tags', '?')})"
        inp = err.get("input")
        if err.get("type") not in ("missing", "extra_forbidden") and not isinstance(inp, (dict, list)):
            msg = f"{msg} (got {inp!r})"
        raise ConfigError(source, loc, msg) from None


def load_model(model_cls: type[M], path: str | Path) -> M:
    """load_yaml + parse_model."""
    return parse_model(model_cls, load_yaml(path), path)


def deep_merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """`over` merged into a copy of `base`, mappings recursively."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out
