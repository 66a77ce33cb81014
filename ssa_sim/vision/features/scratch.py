"""Per-thread work arrays reused from frame to frame by the numpy features."""

from __future__ import annotations

import threading

import numpy as np

_SCRATCH = threading.local()


def scratch(tag: str, shape: tuple[int, ...], dtype=np.float64) -> np.ndarray:
    """A reusable per-thread work array (never returned to callers).

    Double-precision frames of 160x120 are above glibc's mmap threshold: allocated fresh, each costs ~40
    page faults, which on this class of machine is more than the arithmetic. Internal temporaries reuse
    these buffers instead. Each tag is used by one intermediate at a time within a frame.
    """
    pool = getattr(_SCRATCH, "pool", None)
    if pool is None:
        pool = _SCRATCH.pool = {}
    buf = pool.get(tag)
    if buf is None or buf.shape != shape or buf.dtype != dtype:
        buf = pool[tag] = np.empty(shape, dtype)  # one buffer per tag: memory stays bounded
    return buf
