"""A plug-in policy with its own settings (`ssa.settings:`), registered from a user's script and run from
an experiment file through the CLI: the values reach `self.settings`; a bad one is one error line naming
the file and the field, exit status 2, and no output folder."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent("""
    import sys

    from pydantic import Field

    from ssa_sim.cli import main
    from ssa_sim.config import StrictModel
    from ssa_sim.policies.base import AvoidancePolicy, FrameOutcome
    from ssa_sim.policies.registry import register_policy


    class HoverSettings(StrictModel):
        gain: float = Field(1.0, gt=0.0)
        label: str = "plain"


    class HoverPolicy(AvoidancePolicy):
        name = "hover_plugin"
        settings_model = HoverSettings

        def on_frame(self, frame):
            return FrameOutcome()

        def preview(self, frame):
            return False

        def summary(self):
            return {"plugin_gain": self.settings.gain, "plugin_label": self.settings.label}


    register_policy(HoverPolicy.name, HoverPolicy)
    sys.exit(main(sys.argv[1:]))
""")


def _experiment(path: Path, settings: dict) -> Path:
    path.write_text(yaml.safe_dump({
        "name": "plugin", "world": str(ROOT / "worlds" / "open_field.yaml"), "vehicle": "helicopter",
        "segmenter": "ground_truth", "duration_s": 1.0, "output": {"plots": False},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 20}, {"x_m": 0, "y_m": 200}]},
        "ssa": {"policy": "hover_plugin", "settings": settings},
    }))  # fmt: skip
    return path


def _run(tmp_path: Path, exp: Path, out: Path) -> subprocess.CompletedProcess:
    script = tmp_path / "plugin.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl", "PYTHONPATH": str(ROOT)}  # this tree's ssa_sim
    return subprocess.run([sys.executable, str(script), "run", str(exp), "--out", str(out), "--no-progress"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)  # fmt: skip


def test_plugin_settings_reach_the_policy(tmp_path):
    exp = _experiment(tmp_path / "exp.yaml", {"gain": 2.5, "label": "tuned"})
    out = tmp_path / "run"
    res = _run(tmp_path, exp, out)
    assert res.returncode == 0, res.stderr[-2000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["policy"] == "hover_plugin"
    assert summary["plugin_gain"] == 2.5 and summary["plugin_label"] == "tuned"
    assert yaml.safe_load((out / "config.yaml").read_text())["ssa"]["settings"] == {
        "gain": 2.5,
        "label": "tuned",
    }


def test_a_bad_setting_is_one_line_naming_file_and_field(tmp_path):
    exp = _experiment(tmp_path / "bad.yaml", {"gain": -1.0})
    out = tmp_path / "run"
    res = _run(tmp_path, exp, out)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert "bad.yaml" in lines[0] and "ssa.settings.gain" in lines[0]
    assert not out.exists()


def test_an_unknown_setting_is_refused(tmp_path):
    exp = _experiment(tmp_path / "typo.yaml", {"gian": 2.0})
    res = _run(tmp_path, exp, tmp_path / "run")
    assert res.returncode == 2 and "ssa.settings.gian" in res.stderr and "unknown key" in res.stderr
