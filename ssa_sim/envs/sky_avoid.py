"""SkyAvoid: the closed loop as a Gymnasium environment; one step is one camera frame.

    import gymnasium, ssa_sim.envs
    env = gymnasium.make("ssa_sim/SkyAvoid-v0", experiment="experiments/simple_path.yaml")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.unwrapped.ssa_action())   # the SSA baseline

Actions: "decision" (SkyAvoid-v0) Discrete(2), 0 = go on, 1 = avoid (the vehicle's policy climbs or
raises its waypoint, whatever its rule says); "heading_climb" (SkyAvoidSteer-v0) Box([-1, 1]^2), the
heading offset and climb rate of policies/steer.py. Observations: a Dict of the keys asked for (OBSERVATIONS).
Reward: metres of progress towards the active waypoint / 10, minus `crash_penalty` per crash.
terminated: mission completed, height limit, or a crash with terminate_on_crash; truncated: time limit.
info["is_success"]: every waypoint reached without a crash in this episode (what SB3 counts as success).
reset() without a seed draws the run's noise seed from the env's generator (fresh entropy, as Gymnasium
does), so sub-envs of a vector env differ; reset(seed=s) is reproducible. The GL context is made on the
first reset, not in __init__: a vector env's parent, which only reads the spaces, never holds one, so
forked workers can render (see docs/gym.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import gymnasium as gym
import numpy as np

from ssa_sim.errors import ConfigError
from ssa_sim.sim.core import Simulation
from ssa_sim.sim.experiment import load_experiment, resolve_path
from ssa_sim.sim.observers import Observer

OBSERVATIONS = ("image", "sky", "bins", "s_all", "state")
ACTIONS = ("decision", "heading_climb")
PROGRESS_SCALE_M = 10.0  # one reward unit per 10 m flown towards the waypoint
# estimated position (m), velocity (m/s), roll/pitch/yaw (rad): far beyond any flight, so never clipped in one
STATE_BOUND = np.array([1e6] * 3 + [1e3] * 3 + [2 * np.pi] * 3, np.float32)


class _CrashCounter(Observer):
    def __init__(self):
        self.crashes = 0

    def on_reset(self, sim) -> None:
        self.crashes = 0

    def on_event(self, sim, event: tuple) -> None:
        self.crashes += event[1] == "crash"


class SkyAvoidEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, experiment: str | Path = "experiments/simple_path.yaml", vehicle: str | None = None,
                 observation: Sequence[str] | None = None, action: str = "decision", policy: str | None = None,
                 overrides: Sequence[str] = (), terminate_on_crash: bool = False, crash_penalty: float = 100.0,
                 render_mode: str | None = None):  # fmt: skip
        keys = tuple(OBSERVATIONS if observation is None else observation)
        bad = [k for k in keys if k not in OBSERVATIONS]
        if bad or not keys:
            raise ConfigError("SkyAvoid", "observation", f"unknown observation key {bad[0] if bad else None!r} "
                              f"(known: {', '.join(OBSERVATIONS)})")  # fmt: skip
        if action not in ACTIONS:
            raise ConfigError(
                "SkyAvoid", "action", f"unknown action space {action!r} (known: {', '.join(ACTIONS)})"
            )
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(
                "SkyAvoid", "render_mode", f"unknown render mode {render_mode!r} (known: rgb_array)"
            )
        ov = list(overrides)
        if vehicle is not None:
            ov.append(f"vehicle={vehicle}")
        if action == "heading_climb":
            ov.append("ssa.policy=agent_steer")
        elif policy is not None:
            ov.append(f"ssa.policy={policy}")
        if terminate_on_crash:
            ov.append("crash.stop_on_crash=true")
        path = resolve_path(str(experiment))
        if not path.is_file():
            raise ConfigError("SkyAvoid", "experiment", f"experiment file not found: {experiment}")
        self.cfg = load_experiment(path, ov)
        self._crashes = _CrashCounter()
        # the policy's fit was checked at load; no frame is rendered before reset() (see the docstring)
        self.sim = Simulation(self.cfg, observers=[self._crashes])
        fps = self.sim.physics_hz / self.sim.camera_every  # one step per camera frame
        self.metadata = {**self.metadata, "render_fps": int(fps) if float(fps).is_integer() else fps}
        self._last_pending = None
        self.keys, self.action_kind, self.crash_penalty, self.render_mode = (
            keys,
            action,
            float(crash_penalty),
            render_mode,
        )
        cam = self.cfg.camera
        h, w, b = cam.height, cam.width, self.cfg.ssa.n_bins
        spaces = {
            "image": gym.spaces.Box(0, 255, (h, w, 3), np.uint8),
            "sky": gym.spaces.Box(0, 1, (h, w), np.uint8),
            "bins": gym.spaces.Box(0.0, float(h * w), (b,), np.float32),
            "s_all": gym.spaces.Box(0.0, float(h * w), (1,), np.float32),
            "state": gym.spaces.Box(-STATE_BOUND, STATE_BOUND, (9,), np.float32),
        }
        self.observation_space = gym.spaces.Dict({k: spaces[k] for k in keys})
        if action == "decision":
            self.action_space = gym.spaces.Discrete(2)
        else:
            self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    # ---- the Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        # no seed: one drawn from np_random (fresh entropy until seeded), not the experiment's fixed seed
        run_seed = int(seed) if seed is not None else int(self.np_random.integers(2**31 - 1))
        self.sim.reset(seed=run_seed)
        return self._obs(), self._info()

    def step(self, action):
        sim = self.sim
        if self.action_kind == "decision":
            act = int(action)
            if act not in (0, 1):
                raise ValueError(f"action must be 0 (go on) or 1 (avoid), got {action!r}")
        else:
            act = np.clip(np.asarray(action, dtype=float).reshape(2), -1.0, 1.0)
        target = sim.mission.target_enu().copy()
        before = self._distance(target)
        crashes = self._crashes.crashes
        sim.step(act)
        crashed = self._crashes.crashes - crashes
        reward = (before - self._distance(target)) / PROGRESS_SCALE_M - self.crash_penalty * crashed
        reason = sim.loop.stop_reason if sim.loop.done else ""
        terminated = reason in ("completed", "crash", "height_limit")
        truncated = reason == "time_limit"
        return self._obs(), float(reward), terminated, truncated, self._info()

    def render(self):
        if self.render_mode == "rgb_array" and self.sim.loop is not None:
            pf = self.sim.loop.pending
            return None if pf is None else pf.frame.rgb.copy()
        return None

    # ---- baseline and helpers ------------------------------------------------------------------------
    def ssa_action(self):
        """The action the experiment's SSA policy would take on the current frame (the baseline agent)."""
        if self.action_kind == "decision":
            return int(self.sim.policy.preview(self.sim.frame_input()))
        return np.zeros(2, np.float32)

    def _distance(self, target: np.ndarray) -> float:
        p = self.sim.loop.state.position_enu_m
        return float(np.hypot(target[0] - p[0], target[1] - p[1]))

    def _obs(self) -> dict:
        L = self.sim.loop
        pf, est = L.pending, L.est
        out = {}
        if pf is None:  # the run ended: the last frame stays the observation
            pf = self._last_pending
        self._last_pending = pf
        det = pf.detection
        for k in self.keys:
            if k == "image":
                out[k] = np.ascontiguousarray(pf.frame.rgb, dtype=np.uint8)
            elif k == "sky":
                out[k] = np.asarray(pf.sky, dtype=np.uint8)
            elif k == "bins":
                out[k] = np.clip(np.asarray(det.bins, dtype=np.float32), 0.0, None)
            elif k == "s_all":
                out[k] = np.array([max(det.s_all, 0.0)], np.float32)
            else:
                v = np.array(
                    [*est.position_enu_m, *est.velocity_enu_mps, est.roll_rad, est.pitch_rad, est.yaw_rad],
                    np.float32,
                )
                out[k] = np.clip(v, -STATE_BOUND, STATE_BOUND)
        return out

    def _info(self) -> dict:
        L = self.sim.loop
        m, crashes = self.sim.mission, self._crashes.crashes
        return {"time_s": self.sim.time_s, "crashes": crashes, "height_m": float(L.state.height_m),
                "waypoint_index": int(m.target_index), "stop_reason": L.stop_reason,
                "is_success": bool(m.completed and crashes == 0)}  # fmt: skip
