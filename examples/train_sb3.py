"""Train a PPO agent on ssa_sim/SkyAvoid-v0 with stable-baselines3 (the `rl` extra: pip install -e .[rl]).

    python examples/train_sb3.py [--steps N] [--envs K] [--duration S]

The agent sees the SSA bins, the whole-frame sky count and the estimated state, each scaled to about
[-1, 1] by a fixed TransformObservation (the state's units are metres, m/s and radians, see docs/gym.md),
and decides go on (0) or avoid (1) every camera frame. Episodes are short (--duration s of flight) so a
few thousand steps show learning; the success rate is the share of episodes that reached every waypoint
without a crash (info["is_success"]). Prints one line: `ppo <steps> steps: success <rate>`.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.env_util import make_vec_env  # noqa: E402
from stable_baselines3.common.vec_env import SubprocVecEnv  # noqa: E402

import ssa_sim.envs  # noqa: E402, F401 - registers the ids

KEYS = ["bins", "s_all", "state"]


def scaled(env: gym.Env) -> gym.Env:
    """Counts to fractions of the frame; position / 500 m, velocity / 20 m/s, angles / pi (about [-1, 1])."""
    space = env.observation_space
    frame_px = float(space["s_all"].high[0])  # width x height
    scale = np.array([500.0] * 3 + [20.0] * 3 + [np.pi] * 3, np.float32)
    new = gym.spaces.Dict(
        {
            "bins": gym.spaces.Box(0.0, 1.0, space["bins"].shape, np.float32),
            "s_all": gym.spaces.Box(0.0, 1.0, (1,), np.float32),
            "state": gym.spaces.Box(-np.inf, np.inf, (9,), np.float32),
        }
    )

    def f(obs: dict) -> dict:
        return {
            "bins": obs["bins"] / frame_px,
            "s_all": obs["s_all"] / frame_px,
            "state": obs["state"] / scale,
        }

    return gym.wrappers.TransformObservation(env, f, new)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2048, help="PPO time steps (camera frames, all envs)")
    ap.add_argument("--envs", type=int, default=2, help="sub-envs, each in its own process")
    ap.add_argument("--duration", type=float, default=20.0, help="seconds of flight per episode")
    args = ap.parse_args()
    kwargs = {"observation": KEYS, "overrides": [f"duration_s={args.duration:g}"]}
    # spawn: each worker makes its own OpenGL context (a fork of a process that rendered cannot render)
    venv = make_vec_env("ssa_sim/SkyAvoid-v0", n_envs=args.envs, seed=0, env_kwargs=kwargs, wrapper_class=scaled,
                        vec_env_cls=SubprocVecEnv, vec_env_kwargs={"start_method": "spawn"})  # fmt: skip
    model = PPO("MultiInputPolicy", venv, n_steps=256, batch_size=128, seed=0, verbose=0)
    model.learn(total_timesteps=args.steps)
    venv.close()
    rate = np.mean(model.ep_success_buffer) if model.ep_success_buffer else float("nan")
    print(f"ppo {args.steps} steps: success {rate:.2f} over {len(model.ep_success_buffer)} episodes")


if __name__ == "__main__":
    main()
