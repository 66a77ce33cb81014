"""`python -m ssa_sim run` on bad input: one line on stderr, exit status 2, nothing written."""

import subprocess
import sys

import pytest
import yaml


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ssa_sim", *args], capture_output=True, text=True, cwd=cwd)


@pytest.fixture
def good(tmp_path):
    world = tmp_path / "w.yaml"
    world.write_text("name: w\n")
    p = tmp_path / "exp.yaml"
    p.write_text(
        yaml.safe_dump(
            {
                "name": "x",
                "world": str(world),
                "vehicle": "helicopter",
                "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 10}, {"x_m": 50, "y_m": 0}]},
            }
        )
    )
    return p


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--set", "ssa.tau_bx=3"], "--set: ssa.tau_bx: unknown key"),
        (["--set", "condition=upside_down"], "condition"),
        (["--duration", "-5"], "--duration"),
        (["--set", "rates.camera_hz=7"], "rates.camera_hz"),
    ],
)
def test_bad_overrides_exit_2_nothing_written(good, tmp_path, args, needle):
    out = tmp_path / "out"
    r = run_cli("run", str(good), "--out", str(out), "--no-progress", *args)
    assert r.returncode == 2, r.stderr
    err = [ln for ln in r.stderr.splitlines() if not ln.startswith("INFO")]
    assert len(err) == 1 and needle in err[0] and "Traceback" not in r.stderr
    assert not out.exists()
    assert not any(p.name.startswith(".out") for p in tmp_path.iterdir())  # no temporary folder left


def test_bad_file_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nworld: [1,\n")
    r = run_cli("run", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "invalid YAML" in r.stderr and not (tmp_path / "o").exists()
    r = run_cli("run", str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "file not found" in r.stderr


def test_shipped_experiments_load():
    from pathlib import Path

    from ssa_sim.sim.experiment import load_experiment

    root = Path(__file__).resolve().parents[2] / "experiments"
    names = sorted(p.stem for p in root.glob("*.yaml"))
    for required in (
        "simple_path",
        "complex_path",
        "control_250m",
        "simple_path_no_state",
        "simple_path_fixed_wing",
        "complex_path_fixed_wing",
        "control_250m_no_state",
        "control_250m_fixed_wing",
        "park_trees",
        "park_control_190m",
    ):
        assert required in names
    for n in names:
        cfg = load_experiment(root / f"{n}.yaml")
        assert cfg.name == n  # results/<name> is the file's name
