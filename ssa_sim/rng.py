"""Deterministic random streams: one generator per named noise source, derived from the run seed.

Adding a new source never changes the stream of another, because each stream is keyed by its name
(a stable CRC32, not Python's salted hash).
"""

from __future__ import annotations

import zlib

import numpy as np


def stream_key(name: str) -> int:
    return zlib.crc32(name.encode("utf-8"))


def child_rng(seed: int, name: str) -> np.random.Generator:
    """The generator of noise source `name` (e.g. 'sensors.gps') for run seed `seed`."""
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(stream_key(name),))
    return np.random.Generator(np.random.PCG64(ss))
