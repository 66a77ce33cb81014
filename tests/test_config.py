import pytest

from ssa_sim.config import StrictModel, load_model
from ssa_sim.errors import ConfigError


class Thing(StrictModel):
    height: float
    name: str = "x"


def test_unknown_key_named(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text("height: 3\ncolour: red\n")
    with pytest.raises(ConfigError) as e:
        load_model(Thing, p)
    assert e.value.one_line() == f"{p}: colour: unknown key"


def test_bad_yaml_and_missing(tmp_path):
    p = tmp_path / "b.yaml"
    p.write_text("height: [1, 2\n")
    with pytest.raises(ConfigError, match="invalid YAML"):
        load_model(Thing, p)
    with pytest.raises(ConfigError, match="file not found"):
        load_model(Thing, tmp_path / "nope.yaml")
    p.write_text("name: y\n")
    with pytest.raises(ConfigError, match="height: required key is missing"):
        load_model(Thing, p)
