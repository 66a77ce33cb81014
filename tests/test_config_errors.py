"""What a user reads when a file or --set is wrong: a close spelling is offered, and every mistake of a
file is named on the one error line (issue 30, item 11)."""

from __future__ import annotations

import pytest

from ssa_sim.config import parse_model
from ssa_sim.errors import ConfigError
from ssa_sim.sim.experiment import ExperimentConfig
from ssa_sim.sim.overrides import apply_overrides
from ssa_sim.world.schema import WorldSpec


def _err(fn, *args) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        fn(*args)
    return info.value


def test_unknown_key_offers_the_close_spelling():
    e = _err(apply_overrides, {}, ["ssa.tau_bpx=3"], ExperimentConfig)
    assert e.one_line() == "--set: ssa.tau_bpx: unknown key (did you mean 'tau_b_px'?)"


def test_unknown_key_far_from_any_field_gets_no_guess():
    e = _err(apply_overrides, {}, ["ssa.zzzz=3"], ExperimentConfig)
    assert e.one_line() == "--set: ssa.zzzz: unknown key"


def test_nested_unknown_key_in_a_file_offers_the_close_spelling():
    e = _err(parse_model, ExperimentConfig, {"mission": {}, "ssa": {"filter_tau": 1.0}}, "x.yaml")
    assert "ssa.filter_tau: unknown key (did you mean 'filter_tau_s'?)" in e.one_line()


def test_two_mistakes_are_both_named_on_one_line():
    data = {"name": "w", "ground": {"colour": [1, 2]}, "boxes": "no", "sizee": 3}
    e = _err(parse_model, WorldSpec, data, "w.yaml")
    line = e.one_line()
    assert "\n" not in line
    assert line.startswith("w.yaml: ")
    assert "; also " in line
    assert line.count(": ") >= 4, line
