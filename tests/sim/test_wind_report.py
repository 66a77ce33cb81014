"""ssa_sim.report.sensitivity: 95 % t-intervals over seeds, resumed runs read from disk, plots written."""

from __future__ import annotations

import json

import pytest
from scipy import stats

from ssa_sim.report.sensitivity import Cell, main, read_cells


def _summary(h, crashes=0):
    return {"crashes": crashes, "height_mean_m": h, "height_std_m": 0.5, "height_final_m": h, "climbs": 1,
            "wall_time_s": 2.0}  # fmt: skip


def test_interval_is_student_t_over_seeds():
    c = Cell({"vehicle": "helicopter"})
    for i, h in enumerate((250.0, 260.0, 270.0)):
        c.add(_summary(h), i)
    m, half = c.ci("false_climb_m")
    assert m == pytest.approx(10.0)
    assert half == pytest.approx(stats.t.ppf(0.975, 2) * 10.0 / 3**0.5)
    one = Cell({})
    one.add(_summary(255.0), 0)
    assert (
        one.ci("false_climb_m")[0] == 5.0 and one.ci("false_climb_m")[1] != one.ci("false_climb_m")[1]
    )  # nan


def _sweep(tmp_path, name, levels_list):
    runs = []
    for k, (levels, h, status) in enumerate(levels_list):
        d = tmp_path / name / "runs" / f"r{k}"
        d.mkdir(parents=True)
        rec = {"cell": "-".join(levels.values()), "levels": levels, "seed": k, "dir": f"runs/r{k}",
               "config_hash": f"{k:016x}", "status": status}  # fmt: skip
        if status == "ok":
            rec["summary"] = _summary(h)
        else:  # --resume keeps it: the summary is only on disk
            (d / "summary.json").write_text(json.dumps({**_summary(h), "config_hash": f"{k:016x}"}))
        runs.append(rec)
    (tmp_path / name / "manifest.json").write_text(json.dumps({"n_runs": len(runs), "runs": runs}))
    return tmp_path / name


def test_reads_resumed_runs_and_writes_the_plots(tmp_path, capsys):
    axis = "estimator.inject.attitude_bias_deg"
    att = _sweep(tmp_path, "att", [({"vehicle": "helicopter", axis: "0"}, 250.0, "skipped"),
                                   ({"vehicle": "helicopter", axis: "2"}, 300.0, "ok"),
                                   ({"vehicle": "helicopter", axis: "2"}, 310.0, "ok")])  # fmt: skip
    ref = _sweep(tmp_path, "ref", [({"vehicle": "helicopter", "condition": "no_state"}, 360.0, "ok")])
    cells, planned = read_cells(att)
    assert planned == 3 and [c.n for c in cells] == [1, 2]
    assert main(["--attitude", str(att), "--reference", str(ref), "--img", str(tmp_path / "img")]) == 0
    out = capsys.readouterr().out
    assert "| helicopter | 2 | 2 |" in out and "4 runs" in out
    assert (tmp_path / "img" / "sensitivity_attitude.png").stat().st_size > 1000


def test_wind_cells_of_two_sweeps_share_one_table_and_plot(tmp_path, capsys):
    """The compensated cell runs in its own sweep; `--wind A B` pools the cells of both."""
    lv = {"vehicle": "fixed_wing", "condition": "no_state", "window_deg": "5"}
    paper = _sweep(tmp_path, "wind", [({**lv, "path": "control_250m", "wind": "calm"}, 250.0, "ok"),
                                      ({**lv, "path": "control_250m", "wind": "5_light"}, 300.0, "ok")])  # fmt: skip
    comp = _sweep(
        tmp_path, "comp", [({**lv, "path": "control_250m_compensated", "wind": "5_light"}, 250.5, "ok")]
    )
    assert main(["--wind", str(paper), str(comp), "--img", str(tmp_path / "img")]) == 0
    out = capsys.readouterr().out
    assert "## wind (3 of 3 runs)" in out
    assert "| control_250m | 5_light | 1 | 0.00 | 1 | 300.0 | 50.0 |" in out
    assert "| control_250m_compensated | 5_light | 1 | 0.00 | 1 | 250.5 | 0.5 |" in out
    assert (tmp_path / "img" / "sensitivity_wind.png").stat().st_size > 1000
