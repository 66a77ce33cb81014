"""`python -m ssa_sim bench estimator`: closed-loop estimation error over a scripted pattern."""

from __future__ import annotations

import argparse


def register_bench(bench_sub) -> None:
    p = bench_sub.add_parser(
        "estimator",
        help="fly a scripted pattern on the estimate; ends with 'attitude_rms_deg <value>'",
        description="Fly a scripted pattern (straight, turns, accelerations, climbs) with the real vehicle "
        "model closed-loop on the state estimate; print height/attitude error statistics and the "
        "per-tick cost of sensors + estimator. Figures are medians over --repeats runs (seeds seed, "
        "seed+1, ...).",
    )
    p.add_argument("--vehicle", choices=["fixed_wing", "helicopter"], default="fixed_wing")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeats", type=int, default=3, help="runs with consecutive seeds (default 3)")
    p.add_argument("--wind", type=float, default=0.0, metavar="MPS", help="steady wind speed (default 0)")
    p.add_argument("--wind-from", type=float, default=270.0, metavar="DEG",
                   help="where the wind blows from, deg clockwise from north (default 270)")  # fmt: skip
    p.add_argument("--gust", type=float, default=0.0, metavar="MPS", help="gust std per axis (default 0)")
    p.add_argument("--turbulence", choices=["none", "light", "moderate", "severe"], default="none",
                   help="MIL-F-8785C level (fixed wing: JSBSim Milspec); with wind the fixed wing flies its pitot")  # fmt: skip
    p.set_defaults(func=_bench_estimator)


def _bench_estimator(args: argparse.Namespace) -> int:
    import numpy as np
    from tqdm import tqdm

    from ssa_sim.errors import InputError
    from ssa_sim.estimation.bench import fly_pattern, pattern_ticks

    if args.repeats < 1:
        raise InputError("--repeats", None, f"must be at least 1 (got {args.repeats})")
    from ssa_sim.config import parse_model
    from ssa_sim.world.wind import WindConfig

    raw = {
        "speed_mps": args.wind,
        "from_deg": args.wind_from,
        "gust_mps": args.gust,
        "turbulence": args.turbulence,
    }
    wind = parse_model(WindConfig, raw, "bench estimator")
    results = []
    total = pattern_ticks(args.vehicle, 120.0) * args.repeats
    with tqdm(total=total, desc=f"bench estimator {args.vehicle}", unit="tick", leave=False) as bar:
        for i in range(args.repeats):
            results.append(fly_pattern(args.vehicle, args.seed + i, progress=bar, wind=wind))
    print(
        f"vehicle {args.vehicle}  seeds {args.seed}..{args.seed + args.repeats - 1}  "
        f"duration {results[0].duration_s:.0f} s each"
    )
    if not wind.calm:
        print(f"wind {wind.speed_mps:g} m/s from {wind.from_deg:g} deg, gusts {wind.gust_mps:g} m/s, "
              f"turbulence {wind.turbulence}")  # fmt: skip
    print(
        f"{'seed':>5} {'roll':>6} {'pitch':>6} {'att':>6} {'yaw':>6} {'h_mean':>7} {'h_std':>6} {'h_rms':>6} "
        f"{'xy_rms':>6} {'sens_us':>7} {'est_us':>7}"
    )
    for r in results:
        print(
            f"{r.seed:>5} {r.roll_rms_deg:6.2f} {r.pitch_rms_deg:6.2f} {r.attitude_rms_deg:6.2f} "
            f"{r.yaw_rms_deg:6.2f} {r.height_err_mean_m:7.2f} {r.height_err_std_m:6.2f} "
            f"{r.height_err_rms_m:6.2f} {r.horiz_err_rms_m:6.2f} {r.sensors_us_per_tick:7.1f} "
            f"{r.estimator_us_per_tick:7.1f}"
        )

    def med(name):
        return float(np.median([getattr(r, name) for r in results]))

    print(
        "(angles: deg RMS of estimate - truth; heights: m, estimate - truth; cost: CPU microseconds per "
        "physics tick, including ~1 us of timer overhead)"
    )
    print(f"height_error_mean_m {med('height_err_mean_m'):.3f}")
    print(f"height_error_std_m {med('height_err_std_m'):.3f}")
    print(f"height_error_rms_m {med('height_err_rms_m'):.3f}")
    print(f"roll_rms_deg {med('roll_rms_deg'):.3f}")
    print(f"pitch_rms_deg {med('pitch_rms_deg'):.3f}")
    print(f"yaw_rms_deg {med('yaw_rms_deg'):.3f}")
    print(
        f"sensors_plus_estimator_us_per_tick {med('sensors_us_per_tick') + med('estimator_us_per_tick'):.1f}"
    )
    print(f"attitude_rms_deg {med('attitude_rms_deg'):.3f}")
    return 0
