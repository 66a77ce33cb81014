"""Fuzz the vehicle parameter files (load_vehicle_params): the shipped helicopter and EasyStar files,
mutated, and as overrides from an experiment's vehicle.params."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml
from fuzz_helpers import ROOT, check_boundary, dump_yaml, examples, mutated, raw_texts
from hypothesis import given, settings
from hypothesis import strategies as st

from ssa_sim.vehicles.registry import load_vehicle_params

FILES = {
    "helicopter": ROOT / "aircraft" / "helicopter.yaml",
    "fixed_wing": ROOT / "aircraft" / "easystar" / "params.yaml",
}
BASES = {k: yaml.safe_load(p.read_text()) for k, p in FILES.items()}


def _check(d: Path, kind: str, text: str) -> str:
    # The copy sits beside the shipped file's neighbours (the EasyStar params name the JSBSim XML relative
    # to themselves): copy the folder.
    src = FILES[kind].parent
    folder = d / "aircraft"
    if not folder.exists():
        shutil.copytree(src, folder) if kind == "fixed_wing" else folder.mkdir(parents=True)
    f = folder / FILES[kind].name
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return check_boundary("vehicle params", lambda: load_vehicle_params(f, kind=kind), f, workdir=d)


def test_shipped_files_load(tmp_path):
    for kind in FILES:
        assert _check(tmp_path / kind, kind, dump_yaml(BASES[kind])) == "ok"


@settings(max_examples=examples(200))
@given(data=st.data(), kind=st.sampled_from(sorted(FILES)))
def test_mutated_vehicle_file(tmp_path_factory, data, kind):
    doc = data.draw(mutated(BASES[kind]))
    _check(tmp_path_factory.mktemp("v"), kind, dump_yaml(doc))


@settings(max_examples=examples(40))
@given(text=raw_texts(), kind=st.sampled_from(sorted(FILES)))
def test_broken_vehicle_file(tmp_path_factory, text, kind):
    _check(tmp_path_factory.mktemp("v"), kind, text)


@settings(max_examples=examples(150))
@given(data=st.data(), kind=st.sampled_from(sorted(FILES)))
def test_vehicle_overrides(tmp_path_factory, data, kind):
    d = tmp_path_factory.mktemp("v")
    over = data.draw(mutated(BASES[kind]))
    f = FILES[kind]
    check_boundary("vehicle params", lambda: load_vehicle_params(f, overrides=over, kind=kind), f, workdir=d)
