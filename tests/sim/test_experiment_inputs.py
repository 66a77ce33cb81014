"""Inputs a new user writes: the three of the reliability issue fail at load with one line naming the file
and field (exit 2, nothing written); `base:` experiments; worlds relative to the experiment file."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from ssa_sim.errors import ConfigError
from ssa_sim.sim.experiment import load_experiment

ROOT = Path(__file__).resolve().parents[2]
SIMPLE = ROOT / "experiments" / "simple_path.yaml"


def write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(("override", "field"), [({"seed": -1}, "seed"), ({"cruise_speed_mps": 1e308}, "cruise_speed_mps"),
                                                 ({"rates": {"camera_hz": 7}}, "rates.camera_hz")])  # fmt: skip
def test_named_bad_inputs_fail_at_load(tmp_path, override, field):
    exp = write(tmp_path / "mine.yaml", {"base": str(SIMPLE), **override})
    with pytest.raises(ConfigError) as e:
        load_experiment(exp)
    assert e.value.field == field and e.value.source == str(exp)


@pytest.mark.parametrize("override", ["seed: -1", "cruise_speed_mps: 1e308", "rates: {camera_hz: 7}"])
def test_cli_gives_one_line_exit_2_and_writes_nothing(tmp_path, override):
    exp = tmp_path / "mine.yaml"
    exp.write_text(f"base: {SIMPLE}\n{override}\n", encoding="utf-8")
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "ssa_sim", "run", str(exp), "--out", str(out), "--no-progress"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {exp}: ") and "Traceback" not in p.stderr
    assert sorted(x.name for x in tmp_path.iterdir()) == ["mine.yaml"]


def test_base_experiment_is_overridden_and_chained(tmp_path):
    write(tmp_path / "a.yaml", {"base": str(SIMPLE), "name": "a", "ssa": {"tau_b_px": 22}})
    b = write(tmp_path / "b.yaml", {"base": "a.yaml", "name": "b", "seed": 4})
    cfg = load_experiment(b)
    assert (cfg.name, cfg.seed, cfg.ssa.tau_b_px, cfg.ssa.filter_tau_s) == ("b", 4, 22, 1.0)
    ref = load_experiment(SIMPLE)
    assert cfg.camera == ref.camera and cfg.sensors == ref.sensors
    write(tmp_path / "a.yaml", {"base": "b.yaml"})
    with pytest.raises(ConfigError, match="cycle") as e:
        load_experiment(b)
    assert e.value.field == "base"
    with pytest.raises(ConfigError) as e:
        load_experiment(write(tmp_path / "c.yaml", {"base": "missing.yaml"}))
    assert e.value.field == "base" and "not found" in e.value.message


def test_world_relative_to_the_experiment_file(tmp_path, monkeypatch):
    (tmp_path / "worlds").mkdir()
    write(
        tmp_path / "worlds" / "w.yaml",
        {"name": "w", "boxes": [{"name": "b", "x": 0, "y": 50, "w": 5, "d": 5, "height": 9}]},
    )
    exp = write(tmp_path / "exp" / "e.yaml", {}) if (tmp_path / "exp").mkdir() is None else None
    write(exp, {"base": str(SIMPLE), "world": "../worlds/w.yaml"})
    monkeypatch.chdir(ROOT)  # not where the world is
    cfg = load_experiment(exp)
    assert cfg.world_path() == (tmp_path / "worlds" / "w.yaml").resolve()
    assert load_experiment(SIMPLE).world == "worlds/tudelft_campus.yaml"  # shipped form unchanged
