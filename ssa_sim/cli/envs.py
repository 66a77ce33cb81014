"""`bench env`: Gymnasium steps per second with the SSA baseline agent, beside run's camera frame rate."""

from __future__ import annotations

from pathlib import Path

HELP = (
    "Gymnasium env steps/s (SSA baseline agent) beside run's frames/s; ends with 'env_steps_per_s <median>'"
)


def register_bench(bench_sub) -> None:
    p = bench_sub.add_parser("env", help=HELP)
    p.add_argument("--experiment", type=Path, default=Path("experiments/simple_path.yaml"))
    p.add_argument("--duration", type=float, default=60.0, metavar="S", help="simulated seconds per repeat")
    p.add_argument("--repeats", type=int, default=3, help="repeats (the median is reported)")
    p.set_defaults(func=_bench)


def _bench(args) -> int:
    import statistics
    import time

    import gymnasium as gym

    import ssa_sim.envs  # noqa: F401 - registers the ids
    from ssa_sim.errors import ConfigError
    from ssa_sim.sim.core import Simulation

    if not args.duration > 0 or args.repeats < 1:
        raise ConfigError(
            "bench env", "--duration" if not args.duration > 0 else "--repeats", "must be positive"
        )
    ov = [f"duration_s={args.duration}", "stop.on_complete=false"]
    env = gym.make("ssa_sim/SkyAvoid-v0", experiment=str(args.experiment), overrides=ov)
    sps, fps = [], []
    for i in range(args.repeats):
        env.reset(seed=0)
        done, steps, t0 = False, 0, time.perf_counter()
        while not done:
            _, _, term, trunc, _ = env.step(env.unwrapped.ssa_action())
            done, steps = term or trunc, steps + 1
        sps.append(steps / (time.perf_counter() - t0))
        sim = Simulation(env.unwrapped.cfg)  # the same run without the env layer
        t0 = time.perf_counter()
        res = sim.run()
        fps.append(res.camera_frames / (time.perf_counter() - t0))
        print(
            f"repeat {i + 1}: env {steps} steps at {sps[-1]:.1f} steps/s; run {res.camera_frames} frames at {fps[-1]:.1f} frames/s"
        )
    env.close()
    m_env, m_run = statistics.median(sps), statistics.median(fps)
    print(f"run_frames_per_s {m_run:.1f}")
    print(f"env_over_run {m_env / m_run:.3f}")
    print(f"env_steps_per_s {m_env:.1f}")
    return 0
