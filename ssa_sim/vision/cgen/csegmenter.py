"""CSegmenter: a tree's C export, compiled and called through ctypes, the same call as Segmenter.segment."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.vision.cgen.compile import compile_shared
from ssa_sim.vision.cgen.export import generate_c
from ssa_sim.vision.trees.j48 import J48Tree


class CSegmenter:
    """ctypes wrapper of a compiled segmenter; `segment` is the same call as Segmenter.segment.

    Calls `ssa_segment_ws` with a workspace kept per thread and per image size (so a call allocates
    nothing in C; `segment_into` allocates nothing at all).
    """

    def __init__(self, lib_path: str | Path):
        import ctypes

        self._lib = ctypes.CDLL(str(lib_path))
        fn = self._lib.ssa_segment_ws
        fn.restype = ctypes.c_int
        fn.argtypes = [
            ctypes.c_void_p,
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_void_p,
            ctypes.c_void_p,
            ctypes.c_void_p,
            ctypes.c_size_t,
        ]
        self._fn = fn
        nbytes = self._lib.ssa_workspace_bytes
        nbytes.restype = ctypes.c_size_t
        nbytes.argtypes = [ctypes.c_int, ctypes.c_int]
        self._ws_bytes = nbytes
        self._tls = threading.local()
        self.lib_path = Path(lib_path)

    @classmethod
    def build(
        cls,
        tree: J48Tree,
        name: str = "tree",
        m: float = 0.0,
        out_dir: str | Path | None = None,
        native: bool = False,
        extra_flags: tuple[str, ...] = (),
    ) -> CSegmenter:
        return cls(compile_shared(generate_c(tree, name, m), out_dir, native=native, extra_flags=extra_flags))

    def _workspace(self, w: int, h: int) -> tuple[int, int]:
        tls = self._tls
        if getattr(tls, "size", None) != (w, h):
            nbytes = int(self._ws_bytes(w, h))
            tls.ws = np.empty(max(nbytes, 1), np.uint8)  # the C code aligns inside it
            tls.ptr, tls.nbytes, tls.size = _address(tls.ws), nbytes, (w, h)
        return tls.ptr, tls.nbytes

    def segment_into(self, rgb: np.ndarray, sky: np.ndarray, unc: np.ndarray | None = None) -> None:
        """Segment `rgb` (H, W, 3) uint8 into caller-owned C-contiguous `sky` (H, W) uint8 (1 = sky) and
        `unc` (H, W) float32 (or None). No allocation once the thread's workspace for this size exists."""
        if not (
            isinstance(rgb, np.ndarray)
            and rgb.dtype == _U8
            and rgb.ndim == 3
            and rgb.shape[2] == 3
            and rgb.flags.c_contiguous
        ):
            raise InputError(
                "image",
                None,
                f"expected a C-contiguous uint8 (H, W, 3) RGB array, got {getattr(rgb, 'dtype', type(rgb))} {getattr(rgb, 'shape', '')}",
            )
        h, w = rgb.shape[:2]
        tls = self._tls
        last = getattr(tls, "out", None)
        if last is not None and last[0] is sky and last[1] is unc and last[2] == (h, w):
            # the outputs of the previous call (kept alive here, so their addresses cannot change)
            if not (sky.flags.writeable and (unc is None or unc.flags.writeable)):
                raise ValueError("sky and unc must be writeable")
            ws, nbytes = self._workspace(w, h)
            rc = self._fn(_address(rgb), w, h, last[3], last[4], ws, nbytes)
            if rc != 0:
                raise RuntimeError(f"ssa_segment_ws returned {rc}")
            return
        if not (
            isinstance(sky, np.ndarray)
            and sky.dtype == _U8
            and sky.shape == (h, w)
            and sky.flags.c_contiguous
        ):
            raise ValueError(f"sky must be a C-contiguous ({h}, {w}) uint8 array")
        if unc is not None and not (
            isinstance(unc, np.ndarray)
            and unc.dtype == _F32
            and unc.shape == (h, w)
            and unc.flags.c_contiguous
        ):
            raise ValueError(f"unc must be a C-contiguous ({h}, {w}) float32 array or None")
        if not (sky.flags.writeable and (unc is None or unc.flags.writeable)):
            raise ValueError("sky and unc must be writeable")
        ws, nbytes = self._workspace(w, h)
        sky_at, unc_at = _address(sky), None if unc is None else _address(unc)
        rc = self._fn(_address(rgb), w, h, sky_at, unc_at, ws, nbytes)
        if rc == 0 and sky.dtype == _U8 and (unc is None or unc.dtype == _F32):
            tls.out = (sky, unc, (h, w), sky_at, unc_at)
        if rc == -2:
            raise InputError("image", None, f"image {w}x{h} is too small (min 3x3)")
        if rc != 0:
            raise RuntimeError(f"ssa_segment_ws returned {rc}")

    def segment(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """rgb uint8 (H, W, 3) -> (sky mask bool (H, W), uncertainty float32 (H, W)), as Segmenter.segment."""
        if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise InputError(
                "image",
                None,
                f"expected a uint8 (H, W, 3) RGB array, got {getattr(rgb, 'dtype', type(rgb))} {getattr(rgb, 'shape', '')}",
            )
        rgb = np.ascontiguousarray(rgb)
        h, w = rgb.shape[:2]
        sky = np.empty((h, w), np.uint8)
        unc = np.empty((h, w), np.float32)
        self.segment_into(rgb, sky, unc)
        return sky.view(bool), unc


_U8, _F32 = np.dtype(np.uint8), np.dtype(np.float32)


def _address(a: np.ndarray) -> int:
    """Data address of a C-contiguous array. ctypes' from_buffer (a quarter of a microsecond) where the
    buffer is writeable, else numpy's ctypes interface (about a microsecond)."""
    import ctypes

    try:
        return ctypes.addressof(ctypes.c_char.from_buffer(a))
    except (TypeError, ValueError, BufferError):
        return a.ctypes.data
