"""Loop rates as whole numbers of physics ticks: the one helper every multi-rate part uses.

A rate must divide the physics rate and a latency must be a whole number of ticks, so the loop runs on
one integer tick counter (no float drift). Errors are ConfigErrors naming the file and field.
"""

from __future__ import annotations

import math

from ssa_sim.errors import ConfigError

_REL_TOL = 1e-9  # a ratio this close to an integer is that integer (float rates such as 120/7)
_DELAY_TOL_TICKS = 1e-6  # latencies are written in seconds with few digits


def ticks_per(rate_hz: float, physics_hz: float, field: str, source: str = "experiment") -> int:
    """Physics ticks per sample of `rate_hz`; ConfigError unless the rate divides the physics rate."""
    if not (math.isfinite(rate_hz) and rate_hz > 0 and math.isfinite(physics_hz) and physics_hz > 0):
        raise ConfigError(
            source, field, f"rate must be positive and finite (got {rate_hz} Hz at physics {physics_hz} Hz)"
        )
    ratio = physics_hz / rate_hz
    n = round(ratio)
    if n < 1 or abs(ratio - n) > _REL_TOL * max(1.0, ratio):
        raise ConfigError(source, field, f"{rate_hz:g} Hz must divide the physics rate {physics_hz:g} Hz")
    return int(n)


def delay_ticks(delay_s: float, physics_hz: float, field: str, source: str = "experiment") -> int:
    """A latency as a whole number of physics ticks; ConfigError unless it is one."""
    ticks = delay_s * physics_hz
    n = round(ticks) if math.isfinite(ticks) else -1
    if delay_s < 0 or n < 0 or abs(ticks - n) > _DELAY_TOL_TICKS:
        raise ConfigError(
            source, field, f"latency {delay_s:g} s is not a whole number of ticks at {physics_hz:g} Hz"
        )
    return int(n)


def steps_in(dt_s: float, physics_hz: float) -> int:
    """Physics steps in an interval dt_s; ValueError unless it is a whole multiple of the physics step."""
    n = round(dt_s * physics_hz)
    if n < 1 or abs(n - dt_s * physics_hz) > _DELAY_TOL_TICKS:
        raise ValueError(f"dt {dt_s!r} s is not a whole multiple of the physics step 1/{physics_hz:g} s")
    return int(n)
