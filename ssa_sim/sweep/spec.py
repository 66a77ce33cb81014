"""The sweep file: a base experiment and a grid of overrides, parsed once into a frozen `SweepSpec`.

A sweep file looks like::

    name: paper_table
    base: ../simple_path.yaml          # experiment YAML, relative to this file
    seeds: [0, 1, 2]                   # or {start: 0, count: 5}
    set: {duration_s: 300}             # overrides applied to every run (dotted path -> value)
    grid:                              # cross product of the axes, in this order
      vehicle:                         # a named axis: level name -> overrides
        helicopter: {vehicle.kind: helicopter}
        fixed_wing: {base: ../simple_path_fixed_wing.yaml}   # `base` swaps the experiment file
      ssa.tau_b: [0.05, 0.1]           # a parameter axis: dotted path -> list of values
    exclude:                           # cells to leave out (partial matches on level names)
      - {vehicle: fixed_wing, ssa.tau_b: "0.1"}

When the cells are not a cross product (the paper's table: the fixed wing only without state, one
experiment file per cell), list them under `cells:`; each names its levels, and optionally its own base
file and overrides. The grid axes, if any, are crossed with every listed cell::

    cells:
      - {levels: {vehicle: helicopter, path: simple}, base: ../simple_path.yaml}
      - {levels: {vehicle: fixed_wing, path: simple}, base: ../simple_path_fixed_wing.yaml, set: {...}}

Every run is `load_experiment(base, overrides)` with overrides "dotted.key=value"; the seed is one more
override (`seed_key`, default `seed`). A cell is a grid point; its runs differ only in the seed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, model_validator

from ssa_sim.config import StrictModel, load_model, shipped_path
from ssa_sim.errors import ConfigError

BASE_KEY = "base"  # reserved key inside a named level: the experiment file of that level


MAX_SEED = 2**63 - 1  # numpy's SeedSequence takes non-negative seeds
MAX_RUNS = 100_000  # runs in one sweep: a larger grid is a typo (and every run is resolved before any starts)


class SeedRange(StrictModel):
    """`count` consecutive seeds from `start`."""

    start: int = Field(0, ge=0, le=MAX_SEED)
    count: int = Field(ge=0, le=MAX_RUNS)

    def values(self) -> list[int]:
        return list(range(self.start, self.start + self.count))


class CellSpec(StrictModel):
    """One explicitly listed cell: its level names, and optionally its base experiment and overrides."""

    levels: dict[str, str]
    base: str | None = None
    set: dict[str, Any] = Field(default_factory=dict)


class SweepSpec(StrictModel):
    """A parsed sweep file (paths still relative to the file; see `resolve_path`)."""

    name: str | None = None
    base: str
    seeds: list[Annotated[int, Field(ge=0, le=MAX_SEED)]] | SeedRange = Field(default_factory=lambda: [0])
    seed_key: str = "seed"
    set: dict[str, Any] = Field(default_factory=dict)
    cells: list[CellSpec] = Field(default_factory=list)
    grid: dict[str, list[Any] | dict[str, dict[str, Any] | None]] = Field(default_factory=dict)
    exclude: list[dict[str, Any]] = Field(default_factory=list)
    # Resubmissions of a run whose task died with its workers (Dask's KilledWorker), not of a run
    # that raised: that one is a result (recorded as failed) and would fail again.
    retries: int = Field(default=1, ge=0, le=100)

    @model_validator(mode="after")
    def _check(self) -> SweepSpec:
        cell_axes = self.cell_axes()
        for c in self.cells:
            if list(c.levels) != cell_axes:
                raise ValueError(
                    f"every cell must name the same axes in the same order ({cell_axes}), got {list(c.levels)}"
                )
        for axis in cell_axes:
            if axis in self.grid:
                raise ValueError(f"axis {axis!r} is both in cells and in the grid")
        for key in self.exclude:
            for axis in key:
                if axis not in self.grid and axis not in cell_axes:
                    raise ValueError(f"exclude names axis {axis!r}, which is not in the grid")
        return self

    def cell_axes(self) -> list[str]:
        return list(self.cells[0].levels) if self.cells else []

    def seed_values(self) -> list[int]:
        return self.seeds.values() if isinstance(self.seeds, SeedRange) else list(self.seeds)


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (a shipped one from any folder); any problem is a ConfigError
    naming the file and field."""
    path = shipped_path(path)
    spec = load_model(SweepSpec, path)
    seeds = spec.seed_values()
    if not seeds:
        raise ConfigError(path, "seeds", "empty grid: no seeds")
    if len(set(seeds)) != len(seeds):
        raise ConfigError(path, "seeds", "seeds repeat")
    for axis, levels in spec.grid.items():
        if not levels:
            raise ConfigError(path, f"grid.{axis}", "empty grid: the axis has no levels")
        if isinstance(levels, list) and len({_level_label(v) for v in levels}) != len(levels):
            raise ConfigError(path, f"grid.{axis}", "values repeat")
    n_runs = len(seeds) * max(1, len(spec.cells))
    for axis, levels in spec.grid.items():
        n_runs *= len(levels)
        if n_runs > MAX_RUNS:
            raise ConfigError(path, f"grid.{axis}", f"the grid has over {MAX_RUNS} runs; split the sweep")
    if n_runs > MAX_RUNS:
        raise ConfigError(path, "seeds", f"the sweep has {n_runs} runs, over {MAX_RUNS}; split it")
    return spec


def resolve_path(sweep_path: str | Path, p: str) -> Path:
    """A path named in the sweep file, relative to the sweep file's folder (absolute paths stay)."""
    q = Path(p).expanduser()
    return q if q.is_absolute() else (Path(sweep_path).parent / q)


def anchored(spec: SweepSpec, sweep_path: str | Path) -> SweepSpec:
    """`spec` with every experiment path it names made absolute, so a copy of it (the sweep.yaml kept in
    the output folder) expands to the same runs wherever it lies."""

    def fix(p: str | None) -> str | None:
        return None if p is None else str(resolve_path(sweep_path, p).resolve())

    grid = {
        axis: levels if isinstance(levels, list) else
        {name: ({**lv, BASE_KEY: fix(lv[BASE_KEY])} if isinstance(lv, dict) and isinstance(lv.get(BASE_KEY), str) else lv)
         for name, lv in levels.items()}
        for axis, levels in spec.grid.items()
    }  # fmt: skip
    cells = [c.model_copy(update={"base": fix(c.base)}) for c in spec.cells]
    return spec.model_copy(update={"base": fix(spec.base), "cells": cells, "grid": grid})


def _level_label(value: Any) -> str:
    """The level name of a parameter-axis value (what cell names and `exclude` use)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)
