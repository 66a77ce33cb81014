"""A smooth camera path over the campus for benchmarks and render tools: body poses along the simple
path at flight speed, banking in the turns as a flying vehicle would."""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

from ssa_sim.config import DATA_ROOT
from ssa_sim.frames import G0

DEFAULT_WORLD = DATA_ROOT / "worlds" / "tudelft_campus.yaml"


def flight_path(seconds: float, rate_hz: float = 30.0):
    """Body poses (position ENU, roll, pitch, yaw) along a smooth pass over the campus's simple path.

    A spline through waypoints at 25 m/s; yaw follows the track, roll is the coordinated-turn bank
    (tan(phi) = v * yaw_rate / g) and pitch the climb angle, so the horizon moves as it would in flight.
    """
    wp = np.array(
        [
            [-620, 100, 22],
            [-420, 140, 30],
            [-260, 105, 45],
            [-120, 150, 58],
            [60, 120, 50],
            [200, 150, 60],
            [260, 40, 70],
            [120, -120, 55],
            [-60, -150, 45],
            [-250, -60, 40],
        ],
        float,
    )
    seg = np.r_[0, np.cumsum(np.linalg.norm(np.diff(wp, axis=0), axis=1))]
    spl = CubicSpline(seg, wp, axis=0)
    speed = 25.0
    # re-parametrise by arc length (the spline's parameter is only the chord length)
    u = np.linspace(0, seg[-1], 20000)
    arc = np.r_[0, np.cumsum(np.linalg.norm(np.diff(spl(u), axis=0), axis=1))]
    s = np.minimum(np.arange(0, seconds, 1 / rate_hz) * speed, arc[-1])
    uq = np.interp(s, arc, u)
    pos, vel, acc = spl(uq), spl(uq, 1), spl(uq, 2)
    out = []
    for p, v, a in zip(pos, vel, acc, strict=True):
        vh = math.hypot(v[0], v[1])
        yaw = math.atan2(v[0], v[1])
        pitch = math.atan2(v[2], vh)
        # yaw rate = speed x curvature of the horizontal track (the curvature formula holds for any
        # parametrisation)
        curv = (v[0] * a[1] - v[1] * a[0]) / max(vh**3, 1e-9)
        roll = math.atan(speed**2 * -curv / G0)  # right turn (clockwise) = positive roll
        out.append((p, roll, pitch, yaw))
    return out
