"""A SIGTERM whose Interrupted a library swallows (a bare `except:`) still ends the run, and nothing is
committed: the loop raises it again at the next camera frame, and run_experiment before its rename."""

import os
import signal
from pathlib import Path

import pytest

import ssa_sim.sim.run as run_mod
from ssa_sim.atomic import install_signal_handlers
from ssa_sim.errors import Interrupted
from ssa_sim.sim.experiment import experiment_from_dict
from ssa_sim.sim.observers import Observer

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def handlers():
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    install_signal_handlers()
    yield
    install_signal_handlers()  # forget the signal, so later in-process runs are not interrupted
    for s, h in old.items():
        signal.signal(s, h)


def _swallow_sigterm() -> None:
    try:
        os.kill(os.getpid(), signal.SIGTERM)
    except BaseException:  # what a careless library does
        pass


def _cfg():
    return experiment_from_dict({
        "name": "swallow", "world": str(ROOT / "worlds" / "open_field.yaml"), "vehicle": "helicopter",
        "segmenter": "ground_truth", "duration_s": 2.0, "output": {"plots": False},
        "mission": {"waypoints": [{"x_m": 0, "y_m": 0, "height_m": 30}, {"x_m": 0, "y_m": 500}]},
    }, "swallow.yaml")  # fmt: skip


class SwallowingBar(Observer):
    """Stands in for the progress bar; swallows a SIGTERM on the first frame."""

    def __init__(self, *args):
        self.frames = 0

    def on_frame(self, sim, frame) -> None:
        self.frames += 1
        if self.frames == 1:
            _swallow_sigterm()

    def close(self) -> None: ...


def test_a_swallowed_signal_ends_the_run_at_the_next_frame(handlers, tmp_path, monkeypatch):
    monkeypatch.setattr(run_mod, "ProgressBar", SwallowingBar)
    with pytest.raises(Interrupted) as e:
        run_mod.run_experiment(_cfg(), tmp_path / "run")
    assert e.value.signum == signal.SIGTERM
    assert list(tmp_path.iterdir()) == []  # no result, no temporary folder


def test_a_signal_swallowed_after_the_last_frame_commits_nothing(handlers, tmp_path, monkeypatch):
    write = run_mod.write_run_files

    def write_and_swallow(*args, **kw):
        write(*args, **kw)
        _swallow_sigterm()

    monkeypatch.setattr(run_mod, "write_run_files", write_and_swallow)
    with pytest.raises(Interrupted):
        run_mod.run_experiment(_cfg(), tmp_path / "run", progress=False)
    assert list(tmp_path.iterdir()) == []
