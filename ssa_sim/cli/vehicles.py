"""`python -m ssa_sim bench dynamics`: physics + autopilot steps per second, both vehicles.

Each repeat flies `--seconds` of simulated time around a 200 m square with 25 m height changes (so
every autopilot loop works), one vehicle.step per physics tick with the true state as `nav`; the
figure is ticks / wall time of those step() calls. Ends with `jsbsim_steps_per_s <median>`.
"""

from __future__ import annotations

import argparse


def register_bench(bench_sub: argparse._SubParsersAction) -> None:
    p = bench_sub.add_parser(
        "dynamics", help="JSBSim fixed wing + autopilot (and helicopter) steps per second"
    )
    p.add_argument("--seconds", type=float, default=120.0, help="simulated seconds per repeat (default 120)")
    p.add_argument("--repeats", type=int, default=5, help="repeats; the median is reported (default 5)")
    p.add_argument(
        "--fw-params", default=None, help="fixed-wing parameter file (default aircraft/easystar/params.yaml)"
    )
    p.add_argument(
        "--heli-params", default=None, help="helicopter parameter file (default aircraft/helicopter.yaml)"
    )
    p.set_defaults(func=bench_dynamics)


def _fly(vehicle, seconds: float) -> tuple[int, float]:
    """(ticks, wall seconds) of a square pattern flown for `seconds` of simulated time."""
    import time

    import numpy as np

    from ssa_sim.state import NavCommand, VehicleState

    h0 = 30.0
    corners = [(0.0, 200.0, h0 + 25.0), (200.0, 200.0, h0), (200.0, 0.0, h0 + 25.0), (0.0, 0.0, h0)]
    cmds = [NavCommand(np.array(c), 12.0 if vehicle.kind == "fixed_wing" else 10.0) for c in corners]
    if hasattr(vehicle, "trimmed_state"):
        state = vehicle.reset(vehicle.trimmed_state(np.array([0.0, 0.0, h0]), 0.0))
    else:
        state = vehicle.reset(VehicleState(position_enu_m=np.array([0.0, 0.0, h0])))
    dt = 1.0 / vehicle.physics_hz
    n = int(round(seconds * vehicle.physics_hz))
    k = 0
    cmd = cmds[0]
    step = vehicle.step
    t0 = time.perf_counter()
    for i in range(n):
        state = step(cmd, state, dt)
        if i % 30 == 0:  # waypoint switching a few times a second, as a mission would
            p = state.position_enu_m
            c = cmd.target_enu_m
            if (p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 < 225.0:
                k = (k + 1) % 4
                cmd = cmds[k]
    return n, time.perf_counter() - t0


def bench_dynamics(args: argparse.Namespace) -> int:
    import statistics

    from ssa_sim.errors import ConfigError
    from ssa_sim.vehicles import make_vehicle

    if args.seconds <= 0:
        raise ConfigError("--seconds", None, f"must be > 0 (got {args.seconds:g})")
    if args.repeats < 1:
        raise ConfigError("--repeats", None, f"must be >= 1 (got {args.repeats})")
    # Build both first, so that a bad parameter file stops the bench before any figure is printed.
    vehicles = {kind: make_vehicle(kind, params=params, seed=0)
                for kind, params in (("helicopter", args.heli_params), ("fixed_wing", args.fw_params))}  # fmt: skip
    results = {}
    for kind, vehicle in vehicles.items():
        rates = []
        for r in range(args.repeats):
            n, wall = _fly(vehicle, args.seconds)
            rates.append(n / wall)
            print(
                f"{kind} repeat {r + 1}/{args.repeats}: {n} steps in {wall:.3f} s = {n / wall:,.0f} steps/s"
            )
        results[kind] = statistics.median(rates)
    print(f"helicopter_steps_per_s {results['helicopter']:.0f}")
    print(f"jsbsim_steps_per_s {results['fixed_wing']:.0f}")
    return 0
