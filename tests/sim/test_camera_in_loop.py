"""The post-render camera model in the loop: `ideal` leaves the frames alone, a preset changes what the
segmenter sees, deterministically; `sky: random` picks one concrete sky per run seed."""

from pathlib import Path

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import load_experiment
from ssa_sim.sim.observers import Observer

SIMPLE = Path(__file__).resolve().parents[2] / "experiments" / "simple_path.yaml"
pytestmark = pytest.mark.slow


class Frames(Observer):
    def __init__(self):
        self.rgb = []

    def on_frame(self, sim, frame):
        self.rgb.append(frame.rgb.copy())


def frames(*overrides):
    cfg = load_experiment(SIMPLE, ["duration_s=1", *overrides])
    obs = Frames()
    Simulation(cfg, observers=[obs]).run()
    return obs.rgb


def test_presets_change_the_frames_deterministically():
    ideal = frames()
    cmos = frames("camera.effects=uav_cmos")
    assert len(ideal) == len(cmos) == 30
    assert all(not np.array_equal(a, b) for a, b in zip(ideal, cmos, strict=True))
    again = frames("camera.effects=uav_cmos")
    assert all(np.array_equal(a, b) for a, b in zip(cmos, again, strict=True))
    assert not np.array_equal(
        cmos[5], frames("camera.effects=uav_cmos", "seed=1")[5]
    )  # noise follows the seed


def test_shorthand_and_bad_values():
    cfg = load_experiment(SIMPLE, ["camera.effects=analog_link"])
    assert cfg.camera.effects.preset == "analog_link"
    with pytest.raises(ConfigError) as e:
        load_experiment(SIMPLE, ["camera.effects.jpeg_quality=101"])
    assert e.value.field == "camera.effects.jpeg_quality"
    assert e.value.source == "--set camera.effects.jpeg_quality=101"  # the --set is named, not the file


def test_random_sky_is_concrete_and_follows_the_seed():
    skies = {load_experiment(SIMPLE, ["sky=random", f"seed={k}"]).sky for k in range(12)}
    assert "random" not in skies and len(skies) > 2
    a = load_experiment(SIMPLE, ["sky=random", "seed=3"])
    assert a.sky == load_experiment(SIMPLE, ["sky=random", "seed=3"]).sky == a.sensors.ir.sky_preset
