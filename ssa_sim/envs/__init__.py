"""Gymnasium environments over the closed loop, registered on import:

    ssa_sim/SkyAvoid-v0        avoid / go-on decisions (Discrete(2)); the SSA policy is the baseline agent
    ssa_sim/SkyAvoidSteer-v0   heading offset and climb rate (Box([-1, 1]^2))

Keyword arguments of gymnasium.make are those of SkyAvoidEnv (experiment, vehicle, observation, policy,
overrides, terminate_on_crash, crash_penalty, render_mode). Time limits come from the experiment's
duration_s (truncated), so no TimeLimit wrapper is added.
"""

from __future__ import annotations

import os

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # before any OpenGL import

import gymnasium as gym  # noqa: E402

ENV_IDS = ("ssa_sim/SkyAvoid-v0", "ssa_sim/SkyAvoidSteer-v0")


def _register() -> None:
    if ENV_IDS[0] not in gym.registry:
        gym.register(
            ENV_IDS[0], entry_point="ssa_sim.envs.sky_avoid:SkyAvoidEnv", kwargs={"action": "decision"}
        )
    if ENV_IDS[1] not in gym.registry:
        gym.register(
            ENV_IDS[1], entry_point="ssa_sim.envs.sky_avoid:SkyAvoidEnv", kwargs={"action": "heading_climb"}
        )


_register()

__all__ = ["ENV_IDS"]
