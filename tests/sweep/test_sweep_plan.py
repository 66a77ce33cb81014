"""Sweep files and their expansion into runs; malformed files fail with one line and exit 2, nothing run."""

from __future__ import annotations

import socket

import pytest
import yaml
from sweep_helpers import TOY, cli

from ssa_sim.errors import ConfigError
from ssa_sim.sweep.plan import expand, load_plan, yaml_value
from ssa_sim.sweep.spec import load_sweep
from ssa_sim.sweep.testing import TOY_BACKEND


def test_grid_expands_to_cells_times_seeds_in_order(toy_files):
    path = toy_files("""
        name: demo
        base: base.yaml
        seeds: {start: 3, count: 2}
        set: {duration_s: 2}
        grid:
          vehicle:
            helicopter: {vehicle: helicopter}
            fixed_wing: {vehicle: fixed_wing}
          ssa.tau_b: [0.05, 0.1]
        exclude:
          - {vehicle: fixed_wing, ssa.tau_b: 0.1}
    """)
    plan = load_plan(path, TOY_BACKEND)
    assert plan.name == "demo"
    assert list(plan.cells()) == ["helicopter-0.05", "helicopter-0.1", "fixed_wing-0.05"]
    assert [r.seed for r in plan.runs] == [3, 4] * 3
    r = plan.runs[4]
    assert r.levels == {"vehicle": "fixed_wing", "ssa.tau_b": "0.05"}
    assert r.overrides == ("duration_s=2", "vehicle=fixed_wing", "ssa.tau_b=0.05", "seed=3")
    assert (r.cfg.vehicle, r.cfg.ssa.tau_b, r.cfg.seed, r.cfg.duration_s) == ("fixed_wing", 0.05, 3, 2.0)
    assert r.dir_name == f"fixed_wing-0.05-seed3_{r.config_hash[:12]}"
    assert len({x.config_hash for x in plan.runs}) == 6


def test_a_level_can_swap_the_base_experiment(toy_files, tmp_path):
    (tmp_path / "other.yaml").write_text("name: other\npath: complex\n")
    path = toy_files("""
        base: base.yaml
        grid:
          path:
            simple: {}
            complex: {base: other.yaml, sleep_s: 0}
    """)
    plan = load_plan(path, TOY_BACKEND)
    assert [r.cfg.name for r in plan.runs] == ["toy", "other"]
    assert plan.runs[1].base == tmp_path / "other.yaml"
    assert plan.runs[0].cell == "simple"


@pytest.mark.parametrize("value", [0.1, 1e-05, -3, "snow", True, None, [1, 2], {"a": 1.5}, "1e-05", "yes"])
def test_override_values_round_trip_through_yaml(value):
    assert yaml.safe_load(yaml_value(value)) == value


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("base: base.yaml\ngrid: {ssa.tau_q: [1, 2]}\n", "grid.ssa.tau_q.1: "),  # unknown parameter path
        ("base: base.yaml\ngrid:\n  c:\n    a: {ssa.bogus: 1}\n", "grid.c.a: "),
        ("base: base.yaml\ngrid: {path: []}\n", "empty grid"),
        ("base: base.yaml\nseeds: []\n", "empty grid: no seeds"),
        ("base: base.yaml\ngrid: {c: {a: {}}}\nexclude: [{c: a}]\n", "empty grid: every cell is excluded"),
        ("base: missing.yaml\n", "base experiment not found"),
        ("base: base.yaml\ngrid: {duration_s: [-1]}\n", "grid.duration_s.-1"),  # bad value
        ("base: base.yaml\nexclude: [{nope: 1}]\n", "not in the grid"),
        ("base: base.yaml\ngird: {}\n", "gird: unknown key"),
    ],
)
def test_malformed_sweep_raises_config_error_naming_the_entry(toy_files, text, needle):
    path = toy_files(text)
    with pytest.raises(ConfigError) as exc:
        expand(load_sweep(path), path, TOY_BACKEND)
    assert needle in exc.value.one_line()
    assert str(path) in exc.value.one_line()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize(
    ("sweep", "extra", "needle"),
    [
        ("base: base.yaml\ngrid: {ssa.tau_q: [1]}\n", [], "ssa.tau_q"),
        ("base: base.yaml\ngrid: {path: []}\n", [], "empty grid"),
        ("base: base.yaml\n", ["--scheduler", "localhost:8786"], "bad scheduler address"),
        ("base: base.yaml\n", ["--scheduler", "tcp://127.0.0.1:notaport"], "bad scheduler address"),
        (
            "base: base.yaml\n",
            ["--scheduler", "tcp://127.0.0.1:{port}", "--connect-timeout", "1"],
            "cannot reach a Dask scheduler",
        ),  # fmt: skip
    ],
)
def test_cli_malformed_sweep_exit_2_one_line_nothing_run(toy_files, tmp_path, sweep, extra, needle):
    path = toy_files(sweep)
    out = tmp_path / "out"
    extra = [a.replace("{port}", str(_free_port())) for a in extra]
    res = cli("sweep", str(path), "--out", str(out), "--backend", TOY, *extra)
    assert res.returncode == 2, res.stderr
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and needle in err[0], res.stderr
    assert "Traceback" not in res.stderr
    assert not out.exists()  # nothing ran, nothing written


def test_listed_cells_with_their_own_base_are_crossed_with_the_grid(toy_files, tmp_path):
    (tmp_path / "fw.yaml").write_text("name: fw\nvehicle: fixed_wing\nuse_state: false\n")
    path = toy_files("""
        base: base.yaml
        seeds: [0]
        cells:
          - {levels: {vehicle: helicopter, condition: with_state}}
          - {levels: {vehicle: fixed_wing, condition: no_state}, base: fw.yaml, set: {sleep_s: 0.01}}
        grid:
          ssa.tau_b: [0.1, 0.2]
        exclude:
          - {vehicle: helicopter, ssa.tau_b: 0.2}
    """)
    plan = load_plan(path, TOY_BACKEND)
    assert plan.axes == ("vehicle", "condition", "ssa.tau_b")
    assert list(plan.cells()) == [
        "helicopter-with_state-0.1",
        "fixed_wing-no_state-0.1",
        "fixed_wing-no_state-0.2",
    ]
    fw = plan.runs[2]
    assert (fw.cfg.name, fw.cfg.vehicle, fw.cfg.sleep_s, fw.cfg.ssa.tau_b) == ("fw", "fixed_wing", 0.01, 0.2)
    assert fw.levels == {"vehicle": "fixed_wing", "condition": "no_state", "ssa.tau_b": "0.2"}


def test_a_cell_label_contradicting_its_experiment_is_an_error(toy_files):
    path = toy_files("""
        base: base.yaml
        cells:
          - {levels: {vehicle: fixed_wing}}
    """)
    with pytest.raises(
        ConfigError, match="labelled vehicle=fixed_wing but the experiment has vehicle: helicopter"
    ):
        load_plan(path, TOY_BACKEND)


def test_cells_must_name_the_same_axes(toy_files):
    path = toy_files("""
        base: base.yaml
        cells:
          - {levels: {vehicle: helicopter}}
          - {levels: {path: simple}}
    """)
    with pytest.raises(ConfigError, match="same axes"):
        load_sweep(path)


def test_paper_table_sweep_resolves_the_nine_cells_of_section_4():
    from sweep_helpers import ROOT

    from ssa_sim.sweep.backend import SIM_BACKEND
    from ssa_sim.sweep.paper import PAPER, paper_figure

    plan = load_plan(ROOT / "experiments" / "sweeps" / "paper_table.yaml", SIM_BACKEND)
    cells = plan.cells()
    assert len(cells) == 9 and all(len(runs) == 5 for runs in cells.values())
    assert {tuple(r[0].levels.values()) for r in cells.values()} == set(PAPER)
    for runs in cells.values():
        r = runs[0]
        assert paper_figure(r.levels) is not None
        assert (r.cfg.vehicle.kind, r.cfg.condition) == (r.levels["vehicle"], r.levels["condition"])
        if r.levels["path"] == "control_250m":
            assert r.cfg.mission.all_heights_m == 250
        else:
            assert r.cfg.mission.preset == r.levels["path"] and r.cfg.mission.all_heights_m is None
