"""The `defaults:` presets (ssa_sim/sim/presets.py): what an experiment's missing keys mean, and a
default-only experiment flying generated courses it has never seen."""

from pathlib import Path

import pytest
import yaml

from ssa_sim.errors import ConfigError
from ssa_sim.policies.config import SsaConfig
from ssa_sim.sim.experiment import experiment_from_dict, experiment_to_dict, load_experiment
from ssa_sim.sim.run import run_experiment

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "experiments").glob("*.yaml"))


def _without_defaults_key(cfg) -> dict:
    d = experiment_to_dict(cfg)
    d.pop("defaults")
    return d


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_experiments_do_not_depend_on_the_preset(path):
    # The paper table's files give every value the `flown` preset would fill in (or say `defaults:
    # paper`): so the preset cannot change a figure of docs/results.md.
    as_shipped = load_experiment(path)
    paper = load_experiment(path, ["defaults=paper"])
    assert _without_defaults_key(as_shipped) == _without_defaults_key(paper)


def _minimal(vehicle="helicopter", **extra):
    return {
        "name": "minimal",
        "world": "worlds/open_field.yaml",
        "vehicle": vehicle,
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 300, "y_m": 0}]},
        **extra,
    }


def test_flown_is_the_default_and_paper_is_the_model():
    flown = experiment_from_dict(_minimal(), "t")
    paper = experiment_from_dict(_minimal(defaults="paper"), "t")
    assert flown.defaults == "flown" and paper.defaults == "paper"
    assert flown.ssa.tau_b_px == 15.0 and flown.ssa.clearance_m == 4.0 and flown.ssa.filter_rise_tau_s == 0.2
    assert flown.camera.offset_body_m == (0.15, 0.0, 0.45)
    # the paper's model, with the policy resolved to the vehicle's default
    assert paper.ssa == SsaConfig(policy="ascend") and paper.camera.offset_body_m == (0.15, 0.0, 0.0)


def test_the_files_own_keys_and_set_win_over_the_preset():
    cfg = experiment_from_dict(_minimal(ssa={"tau_b_px": 22}), "t", ["camera.offset_body_m=[0.1,0,0.2]"])
    assert cfg.ssa.tau_b_px == 22 and cfg.ssa.clearance_m == 4.0
    assert cfg.camera.offset_body_m == (0.1, 0.0, 0.2)


def test_fixed_wing_defaults_fly_on_through_stars():
    cfg = experiment_from_dict(_minimal("fixed_wing", mission="simple"), "t")
    assert cfg.mission.settle is False and cfg.mission.reach_radius_m == 30.0
    assert cfg.cruise_speed_mps == 12.0 and cfg.ssa.fixed_wing.raise_mode == "to_aircraft_height"
    assert cfg.vehicle.params["autopilot"]["altitude"]["descent_max_mps"] == 0.5
    # the mission's own keys still win
    cfg = experiment_from_dict(
        _minimal("fixed_wing", mission={"preset": "simple", "reach_radius_m": 12}), "t"
    )
    assert cfg.mission.reach_radius_m == 12


def test_unknown_preset_names_the_field():
    with pytest.raises(ConfigError) as exc:
        experiment_from_dict(_minimal(defaults="tuned"), "exp.yaml")
    assert "exp.yaml: defaults: unknown preset 'tuned'" in str(exc.value)


def _course(tmp_path: Path, seed: int) -> dict:
    world = tmp_path / f"course{seed}.yaml"
    world.write_text(
        yaml.safe_dump(
            {
                "name": f"course{seed}",
                "ground": {"size_m": 1500},
                "generators": [{"kind": "obstacle_course", "seed": seed, "length_m": 400, "obstacles": 5}],
            }
        )
    )
    wp = [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 400, "y_m": 0, "height_m": 10}]
    return {
        "name": f"course{seed}",
        "seed": seed,
        "world": str(world),
        "vehicle": "helicopter",
        "mission": {"waypoints": [*wp, wp[0]]},
        "output": {"plots": False},
    }


@pytest.mark.slow
@pytest.mark.parametrize("seed", [11, 12, 13, 14, 15])
def test_default_only_experiment_flies_an_unseen_course(tmp_path, seed):
    # Courses drawn from seeds no run was tuned on: beams level with the camera near both ends (met at
    # the stars' 10 m), buildings, towers, chimneys and gantries at any height between.
    summary = run_experiment(
        experiment_from_dict(_course(tmp_path, seed), "course"), tmp_path / "run", progress=False
    )
    assert summary["completed"] and summary["crashes"] == 0, summary["crash_obstacles"]
