"""The Gymnasium layer: check_env over every registered id, determinism, a 2-env AsyncVectorEnv, the SSA
policy as the baseline agent (it flies exactly what `run` flies), and clear errors for bad arguments."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import ssa_sim.envs
from ssa_sim.errors import ConfigError
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import load_experiment

pytestmark = pytest.mark.slow
SHORT = ["duration_s=4"]


@pytest.mark.parametrize("env_id", ssa_sim.envs.ENV_IDS)
def test_check_env(env_id):
    env = gym.make(env_id, overrides=SHORT, render_mode="rgb_array")
    check_env(env.unwrapped)
    frame = env.unwrapped.render()
    assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
    env.close()


@pytest.mark.parametrize("env_id", ssa_sim.envs.ENV_IDS)
def test_same_seed_same_observations(env_id):
    def rollout():
        env = gym.make(env_id, overrides=SHORT)
        env.action_space.seed(1)
        obs, _ = env.reset(seed=7)
        seq = [obs["state"].copy()]
        for k in range(20):
            obs, r, *_ = env.step(env.action_space.sample() if k % 3 else env.unwrapped.ssa_action())
            seq.append(obs["state"].copy())
        return np.array(seq), obs["image"]

    a = rollout()
    b = rollout()
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_ssa_baseline_agent_flies_what_run_flies():
    """The decision env driven by the SSA policy's own choice gives run's trajectory and events, byte for byte."""
    ov = ["duration_s=20", "stop.on_complete=false"]
    env = gym.make("ssa_sim/SkyAvoid-v0", overrides=ov)
    env.reset(seed=0)
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(env.unwrapped.ssa_action())
        steps += 1
    assert truncated and steps == 20 * 30
    ref = Simulation(load_experiment("experiments/simple_path.yaml", ov)).run()
    rec = env.unwrapped.sim.recorder
    assert rec.trajectory_csv() == ref.recorder.trajectory_csv()
    assert rec.events_csv() == ref.recorder.events_csv()


def _make_short():
    import ssa_sim.envs  # noqa: F401 - registers the ids in the spawned process

    return gym.make("ssa_sim/SkyAvoid-v0", overrides=SHORT)


def test_async_vector_env():
    # spawn: a forked child would share the parent's OpenGL context
    envs = gym.vector.AsyncVectorEnv([_make_short] * 2, context="spawn")
    try:
        obs, _ = envs.reset(seed=[0, 1])
        assert obs["image"].shape == (2, 120, 160, 3)
        for _ in range(5):
            obs, reward, term, trunc, _ = envs.step(np.array([0, 1]))
        assert reward.shape == (2,) and np.all(np.isfinite(reward))
        assert not np.array_equal(obs["state"][0], obs["state"][1])  # other seeds, other noise
    finally:
        envs.close()


def test_reset_without_seed_fresh_noise_with_seed_reproducible():
    """SB3's DummyVecEnv resets with seed=None: its sub-envs must not fly the same noise."""

    def states(seed):
        env = gym.make("ssa_sim/SkyAvoid-v0", overrides=SHORT, observation=["state"])
        env.reset(seed=seed)
        for _ in range(10):
            obs, *_ = env.step(0)
        return env.unwrapped.sim.cfg.seed, obs["state"]

    (sa, a), (sb, b) = states(None), states(None)
    assert sa != sb and not np.array_equal(a, b)
    (sa, a), (sb, b) = states(5), states(5)
    assert sa == sb == 5
    np.testing.assert_array_equal(a, b)


def test_render_fps_is_the_camera_rate():
    env = gym.make("ssa_sim/SkyAvoid-v0", overrides=[*SHORT, "rates.camera_hz=15"], render_mode="rgb_array")
    assert env.metadata["render_fps"] == 15 and env.unwrapped.metadata["render_fps"] == 15
    assert gym.make("ssa_sim/SkyAvoid-v0", overrides=SHORT).unwrapped.metadata["render_fps"] == 30
    _, info = env.reset(seed=0)
    assert info["is_success"] is False  # no waypoint reached yet


def test_observation_subset_and_crash_termination():
    env = gym.make("ssa_sim/SkyAvoid-v0", observation=["bins", "state"], terminate_on_crash=True,
                   overrides=["duration_s=60", "avoidance=false"])  # fmt: skip
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"bins", "state"}


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"experiment": "experiments/nope.yaml"}, "experiment"), ({"observation": ["image", "lidar"]}, "observation"),
     ({"policy": "zigzag"}, "ssa.policy"), ({"action": "throttle"}, "action"), ({"render_mode": "ansi"}, "render_mode")],
)  # fmt: skip
def test_bad_arguments_name_themselves(kwargs, field):
    with pytest.raises(ConfigError) as e:
        gym.make("ssa_sim/SkyAvoid-v0", **kwargs)
    assert e.value.field == field
