"""The paper-vs-ours table groups run folders into the paper's cells."""

import json

import yaml

from ssa_sim.report.paper_table import collect, markdown


def write_run(folder, vehicle, condition, mission, seed, crashes, h, all_heights=None):
    folder.mkdir(parents=True)
    s = {
        "vehicle": vehicle,
        "condition": condition,
        "mission": mission,
        "seed": seed,
        "crashes": crashes,
        "height_mean_m": h,
        "height_std_m": 0.5,
        "climbs": 3,
        "completed": True,
        "sim_time_s": 100.0,
    }
    (folder / "summary.json").write_text(json.dumps(s))
    (folder / "config.yaml").write_text(
        yaml.safe_dump({"mission": {"all_heights_m": all_heights, "waypoints": []}})
    )


def test_cells_and_table(tmp_path):
    write_run(tmp_path / "a", "helicopter", "with_state", "simple", 0, 0, 30.0)
    write_run(tmp_path / "b", "helicopter", "with_state", "simple", 1, 1, 40.0)
    write_run(tmp_path / "c", "helicopter", "with_state", "simple", 0, 0, 250.2, all_heights=250)
    cells = collect([tmp_path])
    assert set(cells) == {
        ("helicopter", "with_state", "simple"),
        ("helicopter", "with_state", "control 250 m"),
    }
    table = markdown(cells)
    assert "| helicopter | with_state | simple | 0 crashes | 2 (0, 1) | 0.5 (0, 1) | 35.0 |" in table
    assert "h = 249.3 m, σ 0.38" in table and "| 250.2 |" in table
