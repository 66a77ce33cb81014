"""A plug-in segmenter with its own settings (`segmenter.settings:`), registered from a user's script and
run from an experiment file through the CLI: the parsed values reach its factory; a bad one is one error
line naming the file and the field, exit status 2, and no output folder. Without settings the resolved
config (and so every shipped run's config_hash) is what it was before the key."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.errors import ConfigError
from ssa_sim.sim.experiment import experiment_to_dict, load_experiment
from ssa_sim.vision import registry
from ssa_sim.vision.registry import SegmenterConfig, check_segmenter, make_segmenter, register_segmenter

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent("""
    import json
    import os
    import sys

    from pydantic import Field

    from ssa_sim.cli import main
    from ssa_sim.config import StrictModel
    from ssa_sim.vision.registry import register_segmenter


    class ProbeSettings(StrictModel):
        gain: float = Field(1.0, gt=0.0)
        label: str = "plain"


    class Probe:
        name = "probe_plugin"

        def __init__(self, settings):
            self.settings = settings
            self.frames = 0

        def segment_frame(self, frame):
            self.frames += 1
            with open(os.environ["SEG_PROBE"], "w") as f:  # what reached the segmenter, and that it ran
                json.dump({"type": type(self.settings).__name__, **self.settings.model_dump(),
                           "frames": self.frames}, f)
            return frame.sky_mask, None


    register_segmenter("probe_plugin", lambda cfg, settings: Probe(settings), ProbeSettings)
    sys.exit(main(sys.argv[1:]))
""")


def _experiment(path: Path, settings: dict) -> Path:
    path.write_text(yaml.safe_dump({
        "name": "plugin", "world": str(ROOT / "worlds" / "open_field.yaml"), "vehicle": "helicopter",
        "segmenter": {"name": "probe_plugin", "settings": settings}, "duration_s": 1.0,
        "output": {"plots": False},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 20}, {"x_m": 0, "y_m": 200}]},
    }))  # fmt: skip
    return path


def _run(tmp_path: Path, exp: Path, out: Path) -> subprocess.CompletedProcess:
    script = tmp_path / "plugin.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl", "PYTHONPATH": str(ROOT),  # this tree's ssa_sim
           "SEG_PROBE": str(tmp_path / "probe.json")}  # fmt: skip
    return subprocess.run([sys.executable, str(script), "run", str(exp), "--out", str(out), "--no-progress"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)  # fmt: skip


def test_plugin_settings_reach_the_segmenter(tmp_path):
    exp = _experiment(tmp_path / "exp.yaml", {"gain": 2.5, "label": "tuned"})
    out = tmp_path / "run"
    res = _run(tmp_path, exp, out)
    assert res.returncode == 0, res.stderr[-2000:]
    probe = json.loads((tmp_path / "probe.json").read_text())
    assert probe["type"] == "ProbeSettings" and probe["gain"] == 2.5 and probe["label"] == "tuned"
    assert probe["frames"] > 1
    assert json.loads((out / "summary.json").read_text())["segmenter"] == "probe_plugin"
    seg = yaml.safe_load((out / "config.yaml").read_text())["segmenter"]
    assert seg["settings"] == {"gain": 2.5, "label": "tuned"}


def test_a_bad_setting_is_one_line_naming_file_and_field(tmp_path):
    exp = _experiment(tmp_path / "bad.yaml", {"gain": -1.0})
    out = tmp_path / "run"
    res = _run(tmp_path, exp, out)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert "bad.yaml" in lines[0] and "segmenter.settings.gain" in lines[0]
    assert not out.exists() and not (tmp_path / "probe.json").exists()


# ---- in process: the registry's rules --------------------------------------------------------------
class _Settings(StrictModel):
    rows: int = Field(2, ge=0)


@pytest.fixture
def plugin():
    seen = []

    def factory(cfg, settings):
        seen.append(settings)
        return registry.GroundTruth()

    register_segmenter("settings_test_seg", factory, _Settings)
    yield seen
    registry.SEGMENTERS.pop("settings_test_seg", None)
    registry.SETTINGS_MODELS.pop("settings_test_seg", None)


def test_factory_gets_parsed_settings_and_unknown_keys_are_refused(plugin):
    make_segmenter(SegmenterConfig(name="settings_test_seg", settings={"rows": 7}))
    make_segmenter(SegmenterConfig(name="settings_test_seg"))  # defaults
    assert plugin == [_Settings(rows=7), _Settings(rows=2)]
    with pytest.raises(ConfigError, match=r"exp.yaml: segmenter.settings.rwos: unknown key"):
        check_segmenter(SegmenterConfig(name="settings_test_seg", settings={"rwos": 1}), "exp.yaml")


def test_an_entry_without_a_model_refuses_settings():
    with pytest.raises(ConfigError) as exc:
        check_segmenter(SegmenterConfig(name="ground_truth", settings={"x": 1}), "exp.yaml")
    assert str(exc.value) == "exp.yaml: segmenter.settings: segmenter 'ground_truth' takes no settings"
    check_segmenter(SegmenterConfig(name="ground_truth"), "exp.yaml")  # empty settings: fine


def test_no_settings_leave_the_resolved_config_as_before():
    # an empty segmenter.settings is left out, so the config_hash of every shipped run is unchanged
    cfg = load_experiment(ROOT / "experiments" / "simple_path.yaml")
    assert cfg.segmenter.settings == {}
    assert set(experiment_to_dict(cfg)["segmenter"]) == {"name", "backend", "m"}
