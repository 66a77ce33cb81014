"""Vector envs: make_vec on the default (fork) start method returns and steps, or names its one fix;
each check runs in its own process group with a timeout, so a regression fails instead of hanging."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
TIMEOUT_S = 120

MAKE_VEC = """
import gymnasium as gym, numpy as np
import ssa_sim.envs
{before}
envs = gym.make_vec("ssa_sim/SkyAvoid-v0", num_envs=2, vectorization_mode="async", overrides=["duration_s=4"])
try:
    obs, _ = envs.reset(seed=[0, 1])
    obs, reward, *_ = envs.step(np.array([0, 1]))
    print("STEPPED", obs["image"].shape, reward.shape)
except Exception as exc:
    print("ERROR", type(exc).__name__, exc)
finally:
    envs.close()
"""


def _run(code: str) -> str:
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl", "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, env=env, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)  # fmt: skip
    try:
        out, _ = p.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)  # the forked workers too
        p.communicate()
        pytest.fail(f"make_vec(async) hung for {TIMEOUT_S} s")
    return out


def test_make_vec_async_fork_returns_and_steps():
    out = _run(MAKE_VEC.format(before=""))
    assert "STEPPED (2, 120, 160, 3) (2,)" in out, out


def test_fork_after_rendering_raises_one_clear_error():
    before = 'e = gym.make("ssa_sim/SkyAvoid-v0", overrides=["duration_s=4"]); e.reset(seed=0)'
    out = _run(MAKE_VEC.format(before=before))
    assert "ERROR SimulationError this process was forked from process" in out, out
    assert "vector_kwargs={'context': 'spawn'}" in out
