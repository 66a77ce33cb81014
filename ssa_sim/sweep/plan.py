"""Expand a sweep into resolved runs, before anything runs.

Every run's experiment is loaded and validated here (through the backend's `load`), so a bad parameter
path or value fails the whole sweep at once, with the grid entry named, and nothing is started.
"""

from __future__ import annotations

import itertools
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ssa_sim.config import shipped_path
from ssa_sim.errors import ConfigError, InputError
from ssa_sim.sweep.backend import Backend
from ssa_sim.sweep.spec import BASE_KEY, SweepSpec, _level_label, load_sweep, resolve_path

log = logging.getLogger(__name__)

HASH_CHARS = 12  # hash prefix in folder names: enough to tell runs apart, short enough to read


@dataclass(frozen=True)
class RunSpec:
    """One run of the sweep: a resolved experiment config and where its results go.

    `levels` maps axis name -> level name (the cell); `dir_name` is `<cell>-seed<k>_<hash12>`.
    """

    cell: str
    levels: dict[str, str]
    seed: int
    base: Path
    overrides: tuple[str, ...]
    cfg: Any
    config_hash: str

    @property
    def name(self) -> str:
        return f"{self.cell}-seed{self.seed}"

    @property
    def dir_name(self) -> str:
        return f"{self.name}_{self.config_hash[:HASH_CHARS]}"


@dataclass(frozen=True)
class SweepPlan:
    """The expanded sweep: its name, the source file, the axis names and every run in grid order."""

    name: str
    source: Path
    axes: tuple[str, ...]
    runs: tuple[RunSpec, ...]
    retries: int
    spec: SweepSpec = field(repr=False)

    def cells(self) -> dict[str, list[RunSpec]]:
        out: dict[str, list[RunSpec]] = {}
        for r in self.runs:
            out.setdefault(r.cell, []).append(r)
        return out


def yaml_value(value: Any) -> str:
    """`value` as the YAML text an override "key=value" carries (round-trips through yaml.safe_load)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=1 << 20, sort_keys=False).strip()
    if text.endswith("\n..."):
        text = text[: -len("\n...")]
    elif text.endswith("..."):
        text = text[:-3].rstrip()
    return text


def override_strings(mapping: dict[str, Any]) -> list[str]:
    return [f"{k}={yaml_value(v)}" for k, v in mapping.items()]


def safe_name(text: str) -> str:
    """A file-name-safe version of a level or cell name."""
    return re.sub(r"[^A-Za-z0-9._=+-]+", "_", text).strip("_") or "_"


def _axis_levels(axis: str, levels: list | dict) -> list[tuple[str, Path | None, dict[str, Any]]]:
    """(level name, base override or None, overrides) for every level of an axis."""
    out = []
    if isinstance(levels, list):  # a parameter axis: the axis name is the dotted path
        for v in levels:
            out.append((_level_label(v), None, {axis: v}))
    else:
        for name, ov in levels.items():
            ov = dict(ov or {})
            base = ov.pop(BASE_KEY, None)
            if base is not None and not isinstance(base, str):
                raise ConfigError(None, f"grid.{axis}.{name}.{BASE_KEY}", "expected a file path")
            out.append((str(name), base, ov))
    return out


def _excluded(levels: dict[str, str], exclude: list[dict[str, Any]]) -> bool:
    return any(all(levels.get(a) == _level_label(v) for a, v in rule.items()) for rule in exclude)


def expand(spec: SweepSpec, source: str | Path, backend: Backend) -> SweepPlan:
    """Every run of `spec` (read from `source`), loaded and hashed through `backend`.

    Raises ConfigError naming the sweep file and the grid entry when an override or a file is bad, or
    when the grid is empty after `exclude`.
    """
    source = Path(source)
    default_base = resolve_path(source, spec.base)
    if not default_base.is_file():
        raise ConfigError(source, "base", f"base experiment not found: {default_base}")
    common = override_strings(spec.set)
    _try_load(backend, default_base, common, source, "set")

    # Listed cells (or one empty cell): (levels, base or None, overrides), each checked on its own.
    listed: list[tuple[dict[str, str], Path | None, dict[str, Any]]] = []
    for k, c in enumerate(spec.cells):
        base = None
        if c.base is not None:
            base = resolve_path(source, c.base)
            if not base.is_file():
                raise ConfigError(source, f"cells[{k}].base", f"experiment not found: {base}")
        _try_load(backend, base or default_base, common + override_strings(c.set), source, f"cells[{k}]")
        listed.append((dict(c.levels), base, dict(c.set)))
    if not listed:
        listed.append(({}, None, {}))

    axes = spec.cell_axes() + list(spec.grid)
    per_axis = []
    for axis in spec.grid:
        try:
            levels = _axis_levels(axis, spec.grid[axis])
        except ConfigError as exc:
            raise ConfigError(source, exc.field, exc.message) from None
        checked = []
        for name, base, ov in levels:
            where = f"grid.{axis}.{name}"
            if base is not None:
                base = resolve_path(source, base)
                if not base.is_file():
                    raise ConfigError(source, f"{where}.{BASE_KEY}", f"experiment not found: {base}")
            # Check this level alone first, so an unknown parameter path is pinned to its grid entry.
            _try_load(backend, base or default_base, common + override_strings(ov), source, where)
            checked.append((name, base, ov))
        per_axis.append(checked)

    seeds = spec.seed_values()
    runs: list[RunSpec] = []
    for levels, base, ov in _cells(listed, per_axis, spec, source, default_base, common):
        cell = "-".join(safe_name(n) for n in levels.values()) or safe_name(spec.name or source.stem)
        for seed in seeds:
            overrides = tuple(ov + [f"{spec.seed_key}={seed}"])
            where = f"cell {cell}, seed {seed}"
            cfg = _try_load(backend, base, overrides, source, where)
            _check_labels(levels, backend.to_dict(cfg), source, cell)
            runs.append(RunSpec(cell, levels, seed, base, overrides, cfg, backend.config_hash(cfg)))
    if not runs:
        raise ConfigError(source, "exclude", "empty grid: every cell is excluded")
    hashes = [r.config_hash for r in runs]
    if len(set(hashes)) != len(hashes):
        dup = next(r for r in runs if hashes.count(r.config_hash) > 1)
        raise ConfigError(source, "grid", f"several runs resolve to the same experiment (e.g. {dup.name})")
    log.debug(
        "sweep %s: %d cells x %d seeds = %d runs",
        spec.name or source.stem,
        len(runs) // len(seeds),
        len(seeds),
        len(runs),
    )
    return SweepPlan(spec.name or source.stem, source, tuple(axes), tuple(runs), spec.retries, spec)


def _check_labels(levels: dict[str, str], cfg: dict, source: Path, cell: str) -> None:
    """A level named after a config field (vehicle, condition, sky...) must agree with the resolved
    experiment, so a table row can never be labelled with a setting the runs did not have."""
    for axis, name in levels.items():
        value = cfg.get(axis)
        if isinstance(value, dict):
            value = value.get("kind")
        if isinstance(value, str) and value != name:
            raise ConfigError(
                source, f"cell {cell}", f"labelled {axis}={name} but the experiment has {axis}: {value}"
            )


def _cells(listed, per_axis, spec: SweepSpec, source: Path, default_base: Path, common: list[str]):
    """(levels, base, overrides) of every cell not excluded: listed cells x the grid's product."""
    for cell_levels, cell_base, cell_ov in listed:
        for combo in itertools.product(*per_axis):
            levels = dict(cell_levels)
            levels.update({axis: name for axis, (name, _, _) in zip(spec.grid, combo, strict=True)})
            if _excluded(levels, spec.exclude):
                continue
            bases = [b for b in [cell_base, *(b for _, b, _ in combo)] if b is not None]
            if len({str(b) for b in bases}) > 1:
                raise ConfigError(source, "grid", f"cell {levels} names several base experiments: {bases}")
            ov = common + override_strings(cell_ov)
            for _, _, o in combo:
                ov += override_strings(o)
            yield levels, (bases[0] if bases else default_base), ov


def load_plan(path: str | Path, backend: Backend) -> SweepPlan:
    """load_sweep + expand."""
    path = shipped_path(path)
    return expand(load_sweep(path), path, backend)


def _try_load(backend: Backend, base: Path, overrides: list[str] | tuple[str, ...], source: Path, where: str):
    try:
        return backend.load(base, tuple(overrides))
    except InputError as exc:
        # The loader names its own source: the base file, or "--set" for an override (the grid entry
        # is named here already, so that part would only repeat it).
        inner = exc.one_line().removeprefix("--set: ")
        raise ConfigError(source, where, inner) from None
