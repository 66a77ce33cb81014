"""Noise primitives shared by the sensor models: block-drawn white noise and Gauss-Markov processes.

Per-tick calls to a numpy generator cost ~1 us each, so every source draws its standard-normal numbers
in blocks and hands them out row by row. The stream is the same whatever the block size the draws are
cut into, because a generator fills a block with the same numbers it would give one by one (row-major).
"""

from __future__ import annotations

import math

import numpy as np

from ssa_sim.rates import delay_ticks, ticks_per

__all__ = ["delay_ticks", "ticks_per_sample"]

BLOCK_ROWS = 2048


class GaussianBlock:
    """Standard-normal rows of width `width` from `rng`, drawn `rows` at a time."""

    __slots__ = ("_rng", "_width", "_rows", "_buf", "_i")

    def __init__(self, rng: np.random.Generator, width: int, rows: int = BLOCK_ROWS):
        self._rng = rng
        self._width = width
        self._rows = rows
        self._buf = np.empty((0, width))
        self._i = 0

    def block(self) -> np.ndarray:
        """A fresh (rows, width) block (used by callers that filter whole blocks)."""
        return self._rng.standard_normal((self._rows, self._width))

    def next(self) -> np.ndarray:
        """The next (width,) row; a view into the block, do not keep it across calls."""
        if self._i >= self._buf.shape[0]:
            self._buf = self.block()
            self._i = 0
        row = self._buf[self._i]
        self._i += 1
        return row


def gm_coefficients(std: float, tau_s: float, dt_s: float) -> tuple[float, float]:
    """(a, s) of the exact discrete first-order Gauss-Markov process b[k+1] = a b[k] + s n[k].

    `std` is the stationary standard deviation and `tau_s` the correlation time, so the process
    statistics do not depend on the sample rate (unlike Paparazzi's Euler-discretised random walk).
    """
    a = math.exp(-dt_s / tau_s)
    return a, std * math.sqrt(max(0.0, 1.0 - a * a))


class GaussMarkovBlock:
    """A (width,) Gauss-Markov process sampled every dt, started from its stationary distribution.

    Each call to `next_block()` returns the next `rows` samples, filtered with scipy's lfilter so the
    recursion runs in C.
    """

    def __init__(
        self,
        rng: np.random.Generator,
        width: int,
        std: np.ndarray | float,
        tau_s: float,
        dt_s: float,
        rows: int = BLOCK_ROWS,
    ):
        self._gauss = GaussianBlock(rng, width, rows)
        std = np.broadcast_to(np.asarray(std, dtype=float), (width,)).copy()
        self._a = math.exp(-dt_s / tau_s)
        self._s = std * math.sqrt(max(0.0, 1.0 - self._a * self._a))
        # Stationary start: the first sample is drawn from N(0, std^2).
        self._state = std * rng.standard_normal(width)
        self._first = True

    def next_block(self) -> np.ndarray:
        from scipy.signal import lfilter  # here, not at the top: importing it costs ~1 s per CLI start

        n = self._gauss.block() * self._s
        if self._first:
            # b[0] = stationary draw; b[k] = a b[k-1] + s n[k]
            n[0] = self._state
            out = lfilter([1.0], [1.0, -self._a], n, axis=0)
            self._first = False
        else:
            out = lfilter([1.0], [1.0, -self._a], n, axis=0, zi=(self._a * self._state)[None, :])[0]
        self._state = out[-1].copy()
        return out


def ticks_per_sample(rate_hz: float, physics_hz: float, field: str, source: str = "sensors") -> int:
    """Physics ticks between two samples of a sensor (ssa_sim.rates.ticks_per)."""
    return ticks_per(rate_hz, physics_hz, field, source)
