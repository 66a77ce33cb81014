"""Shared machinery to load YAML files into typed, frozen pydantic models at the boundary.

Each subpackage owns its own models (world/schema.py, vehicles/..., sim/experiment.py); they subclass
`StrictModel` and are parsed with `parse_model`, which turns any validation problem into one
`ConfigError` line naming the file and the field.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from ssa_sim.errors import ConfigError

# The checkout's root, and where the shipped worlds/, aircraft/ and experiments/ are: the checkout itself
# (editable install), else the copy a built wheel carries (setup.py) in the package's _data folder.
PROJECT_ROOT = Path(__file__).resolve().parents[1]
DATA_ROOT = PROJECT_ROOT if (PROJECT_ROOT / "worlds").is_dir() else Path(__file__).resolve().parent / "_data"

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are errors, instances are immutable, and no float field
    accepts inf or nan (`.inf` in a file is a typo or a trap, never a physical value)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def shipped_path(p: str | Path) -> Path:
    """`p` as given when it exists (or is absolute), else the shipped file of that name under DATA_ROOT
    when there is one (so `run experiments/simple_path.yaml` works from any folder), else `p` as given
    (so an error names what the user typed)."""
    path = Path(p)
    if path.is_absolute() or path.exists():
        return path
    shipped = DATA_ROOT / path
    return shipped if shipped.exists() else path


_PARSED: dict[str, Any] = {}  # sha1 of a file's bytes -> its parsed YAML
_PARSED_MAX = 512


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
    raw = path.read_bytes()
    key = hashlib.sha1(raw).hexdigest()
    if key in _PARSED:  # a sweep expands hundreds of runs from the same few files
        return copy.deepcopy(_PARSED[key])
    try:
        data = yaml.safe_load(raw.decode("utf-8"))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(path, where, f"invalid YAML: {problem}") from None
    except UnicodeDecodeError:
        raise ConfigError(path, None, "not a UTF-8 text file") from None
    if len(_PARSED) >= _PARSED_MAX:
        _PARSED.clear()
    _PARSED[key] = data
    return copy.deepcopy(data)


def field_path(loc: tuple[Any, ...]) -> str:
    """Turn a pydantic error location ('boxes', 3, 'height') into 'boxes[3].height'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def model_in(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model an annotation holds (`Model`, `Model | None`, `list[Model]`...), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()) or ():
        found = model_in(arg)
        if found is not None:
            return found
    return None


def did_you_mean(model_cls: type[BaseModel] | None, key: str) -> str:
    """' (did you mean 'x'?)' when `model_cls` has a field spelt like `key`, else ''."""
    if model_cls is None:
        return ""
    close = difflib.get_close_matches(str(key), list(model_cls.model_fields), n=1, cutoff=0.75)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _model_at(model_cls: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The model that holds the last key of `loc` (indices skipped), walking the field annotations."""
    model: type[BaseModel] | None = model_cls
    for part in loc[:-1]:
        if model is None:
            return None
        if isinstance(part, int) or part not in model.model_fields:
            continue
        model = model_in(model.model_fields[part].annotation)
    return model


def _one_error(model_cls: type[BaseModel], err: dict, prefix: str) -> tuple[str, str]:
    """(field path, message) of one pydantic error."""
    raw_loc = tuple(err.get("loc", ()))
    loc = field_path(raw_loc)
    if prefix:
        loc = f"{prefix}.{loc}" if loc != "(top level)" else prefix
    msg = err.get("msg", "invalid value")
    if err.get("type") == "extra_forbidden":
        msg = "unknown key" + (did_you_mean(_model_at(model_cls, raw_loc), raw_loc[-1]) if raw_loc else "")
    elif err.get("type") == "missing":
        msg = "required key is missing"
    elif err.get("type") == "union_tag_invalid":  # a tagged union's `kind:` names no member
        ctx = err.get("ctx") or {}
        loc = f"{loc}.kind" if loc != "(top level)" else "kind"
        msg = f"unknown kind {ctx.get('tag')!r} (one of {ctx.get('expected_tags', '?')})"
    inp = err.get("input")
    if err.get("type") not in ("missing", "extra_forbidden") and not isinstance(inp, (dict, list)):
        msg = f"{msg} (got {inp!r})"
    return loc, msg


MAX_REPORTED = 5  # mistakes named in one error line; a file with more is far from any schema


def parse_model(model_cls: type[M], data: Any, source: str | Path, prefix: str = "") -> M:
    """Validate `data` against `model_cls`; every problem (up to MAX_REPORTED) goes into one ConfigError
    line: the first names the field, the others follow as '; also FIELD: message'."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(source, prefix or None, f"expected a mapping, got {type(data).__name__}")
    try:
        return model_cls.model_validate(data)
    except ValidationError as exc:
        errors = [_one_error(model_cls, e, prefix) for e in exc.errors()]
        loc, msg = errors[0]
        more = [f"{f}: {m}" for f, m in errors[1:MAX_REPORTED]]
        if len(errors) > MAX_REPORTED:
            more.append(f"{len(errors) - MAX_REPORTED} more")
        if more:
            msg += "; also " + "; ".join(more)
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
