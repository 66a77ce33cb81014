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


def test_atomic_results_have_ordinary_permissions(tmp_path):
    import os
    import stat

    from ssa_sim.atomic import atomic_dir, write_text

    mask = os.umask(0o022)
    try:
        with atomic_dir(tmp_path / "run") as d:
            write_text(d / "summary.json", "{}")
        write_text(tmp_path / "x.txt", "hi")
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "run").stat().st_mode) == 0o755
    assert stat.S_IMODE((tmp_path / "run" / "summary.json").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "x.txt").stat().st_mode) == 0o644
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
