"""Experiment files: overrides, errors naming the key, mission presets, resolved dict and hash."""

import pytest
import yaml

from ssa_sim.errors import ConfigError
from ssa_sim.sim import mission as mission_mod
from ssa_sim.sim.experiment import (
    ExperimentConfig,
    config_hash,
    experiment_to_dict,
    load_experiment,
)
from ssa_sim.sim.overrides import apply_overrides

BASE = {
    "name": "t",
    "world": "WORLD",
    "vehicle": "helicopter",
    "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 100, "y_m": 0}]},
}


@pytest.fixture
def exp(tmp_path):
    world = tmp_path / "w.yaml"
    world.write_text("name: w\n")

    def make(extra=None, name="e.yaml"):
        data = {**BASE, "world": str(world), **(extra or {})}
        p = tmp_path / name
        p.write_text(yaml.safe_dump(data))
        return p

    return make


def test_defaults_and_shorthands(exp):
    cfg = load_experiment(exp())
    assert cfg.vehicle.kind == "helicopter"
    assert cfg.condition == "with_state" and cfg.ssa.use_state is True
    assert cfg.rates.camera_hz == 30.0 and cfg.camera.width == 160
    assert len(cfg.mission.waypoints) == 2


def test_overrides_are_yaml_values(exp):
    cfg = load_experiment(
        exp(),
        [
            "condition=no_state",
            "seed=3",
            "ssa.tau_b_px=40",
            "vehicle=fixed_wing",
            "mission.reach_radius_m=25",
            "vehicle.params={autopilot: {altitude: {descent_max_mps: 1.0}}}",
        ],
    )
    assert cfg.condition == "no_state" and cfg.ssa.use_state is False
    assert cfg.seed == 3 and isinstance(cfg.seed, int)
    assert cfg.ssa.tau_b_px == 40.0
    assert cfg.vehicle.kind == "fixed_wing" and cfg.vehicle.params == {
        "autopilot": {"altitude": {"descent_max_mps": 1.0}}
    }
    assert cfg.mission.reach_radius_m == 25.0


@pytest.mark.parametrize(
    "override,key",
    [
        ("ssa.tau_bx=40", "ssa.tau_bx"),
        ("nonsense=1", "nonsense"),
        ("rates.camera.hz=3", "rates.camera"),
        ("ssa.fixed_wing.bogus=1", "ssa.fixed_wing.bogus"),
    ],
)
def test_unknown_override_key_is_named(exp, override, key):
    with pytest.raises(ConfigError) as e:
        load_experiment(exp(), [override])
    assert e.value.source == "--set" and e.value.field == key
    assert "unknown key" in e.value.one_line()


def test_bad_override_syntax_and_value(exp):
    with pytest.raises(ConfigError, match="expected key=value"):
        load_experiment(exp(), ["seed"])
    with pytest.raises(ConfigError) as e:
        load_experiment(exp(), ["condition=sideways"])
    assert e.value.field == "condition"
    with pytest.raises(ConfigError) as e:
        load_experiment(exp(), ["rates.camera_hz=-3"])
    assert e.value.field == "rates.camera_hz"


def test_file_errors_name_the_field(exp, tmp_path):
    with pytest.raises(ConfigError) as e:
        load_experiment(exp({"colour": "red"}))
    assert e.value.field == "colour" and e.value.source.endswith("e.yaml")
    with pytest.raises(ConfigError, match="world file not found"):
        load_experiment(exp({"world": str(tmp_path / "missing.yaml")}))
    with pytest.raises(ConfigError) as e:
        load_experiment(exp({"mission": {"waypoints": [{"x_m": 0, "y_m": 0}]}}))
    assert e.value.field.startswith("mission")
    with pytest.raises(ConfigError) as e:
        load_experiment(exp({"mission": "no_such_mission"}))
    assert e.value.field == "mission.preset" and "unknown mission" in e.value.message
    with pytest.raises(ConfigError) as e:
        load_experiment(exp({"ssa": {"use_state": False}}))
    assert e.value.field == "ssa.use_state"
    with pytest.raises(ConfigError, match="vehicle: Input should be"):
        load_experiment(exp({"vehicle": None}))


def test_mission_preset_filled_in(exp, tmp_path, monkeypatch):
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / "square.yaml").write_text(
        yaml.safe_dump(
            {
                "description": "square",
                "reach_radius_m": 7,
                "waypoints": [
                    {"x_m": 0, "y_m": 0, "height_m": 10},
                    {"x_m": 50, "y_m": 0},
                    {"x_m": 50, "y_m": 50},
                ],
            }
        )
    )
    monkeypatch.setattr(mission_mod, "MISSIONS_DIR", tmp_path / "m")
    cfg = load_experiment(exp({"mission": "square"}))
    assert cfg.mission.preset == "square" and len(cfg.mission.waypoints) == 3
    assert cfg.mission.reach_radius_m == 7
    cfg2 = load_experiment(
        exp({"mission": {"preset": "square", "all_heights_m": 250}}), ["mission.reach_radius_m=3"]
    )
    assert cfg2.mission.reach_radius_m == 3
    assert all(w.height_m == 250 for w in cfg2.mission.resolved_waypoints())
    # The resolved dict is self-contained: it loads again without the preset folder.
    d = experiment_to_dict(cfg2)
    assert d["mission"]["waypoints"][2] == {
        "x_m": 50.0,
        "y_m": 50.0,
        "height_m": None,
        "leg_height_m": None,
        "label": "",
    }


def test_resolved_dict_round_trips_and_hash_is_stable(exp, tmp_path):
    cfg = load_experiment(exp(), ["seed=5"])
    d = experiment_to_dict(cfg)
    again = tmp_path / "again.yaml"
    again.write_text(yaml.safe_dump(d))
    cfg2 = load_experiment(again)
    assert cfg2 == cfg
    assert config_hash(cfg2) == config_hash(cfg)
    assert config_hash(load_experiment(exp(), ["seed=6"])) != config_hash(cfg)


def test_apply_overrides_does_not_touch_input():
    data2 = {"ssa": {"tau_b_px": 1}}
    out = apply_overrides(data2, ["ssa.tau_b_px=2"], ExperimentConfig)
    assert data2 == {"ssa": {"tau_b_px": 1}} and out["ssa"]["tau_b_px"] == 2


def test_camera_models(exp):
    cfg = load_experiment(exp(), ["camera.tilt_deg=3"])
    assert cfg.camera.model().tilt_rad == pytest.approx(0.05235987756) and cfg.camera.ssa_model().tilt_rad > 0
    cfg = load_experiment(exp(), ["camera.tilt_deg=3", "camera.ssa_assumes_untilted=true"])
    assert cfg.camera.model().tilt_rad > 0 and cfg.camera.ssa_model().tilt_rad == 0.0
    assert cfg.camera.ssa_model().fx == cfg.camera.model().fx


def test_bad_segmenter_and_vehicle_params_fail_at_load_naming_the_field():
    from pathlib import Path

    import pytest

    from ssa_sim.errors import ConfigError
    from ssa_sim.sim.experiment import load_experiment

    exp = Path(__file__).resolve().parents[2] / "experiments" / "simple_path.yaml"
    with pytest.raises(ConfigError) as e:
        load_experiment(exp, ["segmenter=no_such_tree"])
    # set on the command line, so the --set is named, not the file (issue 30, item 11)
    assert e.value.field == "segmenter" and e.value.source == "--set segmenter=no_such_tree"
    with pytest.raises(ConfigError) as e:
        load_experiment(exp, ["vehicle.params={limits: {no_such_limit: 3}}"])
    assert e.value.field.startswith("vehicle.params.") and e.value.source.startswith("--set vehicle.params=")
    load_experiment(exp, ["segmenter=ground_truth"])  # the renderer's own mask stays allowed
