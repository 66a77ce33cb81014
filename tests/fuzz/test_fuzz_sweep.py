"""Fuzz the sweep boundary (load_sweep + expand, what `sweep --dry-run` does) with the real experiment
backend: every run of a mutated sweep is resolved, or one error names the sweep file (or the experiment
file a level points at) and the field."""

from __future__ import annotations

from pathlib import Path

from fuzz_helpers import ROOT, check_boundary, dump_yaml, examples, mutated, raw_texts
from hypothesis import given, settings

from ssa_sim.sweep.backend import SIM_BACKEND
from ssa_sim.sweep.plan import expand
from ssa_sim.sweep.spec import load_sweep

SMOKE_BASE = str(ROOT / "experiments" / "sweeps" / "smoke_base.yaml")
BASE_SWEEP = {
    "name": "fuzz_sweep",
    "base": SMOKE_BASE,
    "seeds": {"start": 0, "count": 2},
    "set": {"duration_s": 5, "ssa.tau_b_px": 25},
    "grid": {
        "condition": {"with_state": {"condition": "with_state"}, "no_state": {"condition": "no_state"}},
        "ssa.filter_tau_s": [0.3, 1.0],
    },
    "exclude": [{"condition": "no_state", "ssa.filter_tau_s": 1.0}],
    "retries": 1,
}
BASE_CELLS = {
    "name": "fuzz_cells",
    "base": SMOKE_BASE,
    "seeds": [0, 1],
    "cells": [
        {"levels": {"vehicle": "helicopter", "condition": "with_state"}, "set": {"condition": "with_state"}},
        {
            "levels": {"vehicle": "helicopter", "condition": "no_state"},
            "base": SMOKE_BASE,
            "set": {"condition": "no_state"},
        },
    ],
}
EXPERIMENTS = (str(ROOT / "experiments"),)


def _check(d: Path, text: str) -> str:
    f = d / "sweep.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return check_boundary(
        "sweep", lambda: expand(load_sweep(f), f, SIM_BACKEND), f, workdir=d, sources=EXPERIMENTS
    )


def test_bases_expand(tmp_path):
    assert _check(tmp_path, dump_yaml(BASE_SWEEP)) == "ok"
    assert _check(tmp_path, dump_yaml(BASE_CELLS)) == "ok"


@settings(max_examples=examples(200))
@given(doc=mutated(BASE_SWEEP))
def test_mutated_grid_sweep(tmp_path_factory, doc):
    _check(tmp_path_factory.mktemp("s"), dump_yaml(doc))


@settings(max_examples=examples(120))
@given(doc=mutated(BASE_CELLS))
def test_mutated_cells_sweep(tmp_path_factory, doc):
    _check(tmp_path_factory.mktemp("s"), dump_yaml(doc))


@settings(max_examples=examples(40))
@given(text=raw_texts())
def test_broken_sweep_file(tmp_path_factory, text):
    _check(tmp_path_factory.mktemp("s"), text)
