"""Export a trained tree AND the features it needs as one portable C99 file.

The generated file defines

    int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out);

`rgb` is row-major interleaved RGB (h * w * 3 bytes); `sky_out` receives 1 (sky) / 0, `uncert_out`
(may be NULL) the leaf's minority-class proportion. Returns 0, or -1 if memory could not be allocated.

Bit-exact agreement with the Python segmenter: the feature code in `cfeatures.py` mirrors the float32
operation order of ssa_sim/vision/features.py, thresholds and uncertainties are written as C99 hex float
literals (exact), and the file must be compiled WITHOUT floating-point contraction or fast-math
(`-ffp-contract=off`; `compile_shared` does that, with -O3 so that the window loops vectorise), so every float32 operation rounds like numpy's.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.vision.tree import J48Tree

log = logging.getLogger(__name__)

CFLAGS = ["-std=c99", "-O3", "-ffp-contract=off", "-fno-fast-math", "-shared", "-fPIC"]


def c_float(x: float) -> str:
    """Exact C99 literal of a float32 value (hex float)."""
    v = float(np.float32(x))
    if v == 0.0:
        return "0.0f"
    return f"{v.hex()}f"


def tree_c_body(tree: J48Tree, cond, thresholds: np.ndarray | None = None, indent: str = "        ") -> str:
    """Nested if/else evaluating the tree for pixel `i`; `cond(paper_id, threshold)` is the C test."""
    t = tree.tree_
    thr = t.threshold if thresholds is None else np.asarray(thresholds, np.float32)
    cls, unc = t.leaf_values()
    out: list[str] = []

    def visit(k: int, ind: str) -> None:
        if t.feature[k] < 0:
            out.append(f"{ind}sky = {int(cls[k])}; unc = {c_float(unc[k])}; /* leaf {k}: {t.counts[k][0]:.0f}/{t.counts[k][1]:.0f} */")
            return
        fid = tree.feature_ids_[t.feature[k]]
        out.append(f"{ind}if ({cond(fid, float(thr[k]))}) {{ /* f{fid} <= {float(thr[k]):.7g} */")
        visit(int(t.left[k]), ind + "    ")
        out.append(f"{ind}}} else {{")
        visit(int(t.right[k]), ind + "    ")
        out.append(f"{ind}}}")

    visit(0, indent)
    return "\n".join(out)


def generate_c(tree: J48Tree, name: str = "tree", m: float = 0.0, debug_planes: bool = False) -> str:
    """The complete C99 source for `tree` (thresholds shifted by m * sigma when m != 0)."""
    from ssa_sim.vision import cfeatures
    from ssa_sim.vision.tree import shifted_thresholds

    used = sorted(set(int(tree.feature_ids_[f]) for f in tree.tree_.feature if f >= 0))
    plan = cfeatures.plan(used, debug_planes=debug_planes)
    thr = None if m == 0.0 else shifted_thresholds(tree.tree_, tree.feature_sigma_, m)
    body = tree_c_body(tree, lambda fid, t: cfeatures.condition(plan, fid, t), thr)
    return cfeatures.render(
        plan, body, comment=f"ssa_sim sky segmenter '{name}' (m = {m}), features {used}", debug_planes=debug_planes
    )


# --------------------------------------------------------------------------------------------------
# Compiling and loading (tests, `bench segment --backend c`)
# --------------------------------------------------------------------------------------------------
def cache_dir() -> Path:
    base = os.environ.get("SSA_SIM_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "ssa_sim")
    return Path(base) / "cseg"


def find_compiler() -> str:
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if not cc:
        raise InputError("--backend c", None, "no C compiler found (install cc/gcc or set CC)")
    return cc


def compile_shared(source: str, out_dir: str | Path | None = None, native: bool = False) -> Path:
    """Compile C source to a shared library (cached by content hash and flags); returns its path.

    native=True adds `-march=native` (vector units of this CPU; the float results are unchanged because
    contraction stays off) and falls back to the portable flags if the compiler refuses it.
    """
    cc = find_compiler()
    flags = [*CFLAGS, "-march=native"] if native else list(CFLAGS)
    key = hashlib.sha256((source + " ".join(flags) + cc).encode()).hexdigest()[:16]
    out_dir = Path(out_dir) if out_dir is not None else cache_dir()
    out_dir.mkdir(parents=True, exist_ok=True)
    lib = out_dir / f"ssa_seg_{key}.so"
    if lib.is_file():
        return lib
    with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
        src = Path(tmp) / "seg.c"
        src.write_text(source)
        tmp_lib = Path(tmp) / lib.name
        proc = subprocess.run([cc, *flags, "-o", str(tmp_lib), str(src), "-lm"], capture_output=True, text=True)
        if proc.returncode != 0:
            if native:
                log.info("-march=native refused by %s; compiling with portable flags", cc)
                return compile_shared(source, out_dir, native=False)
            raise RuntimeError(f"C compilation failed ({cc}):\n{proc.stderr[-4000:]}")
        os.replace(tmp_lib, lib)
    return lib


class CSegmenter:
    """ctypes wrapper of a compiled `ssa_segment`; same call as Segmenter.segment."""

    def __init__(self, lib_path: str | Path):
        import ctypes

        self._lib = ctypes.CDLL(str(lib_path))
        fn = self._lib.ssa_segment
        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
        self._fn = fn
        self.lib_path = Path(lib_path)

    @classmethod
    def build(
        cls, tree: J48Tree, name: str = "tree", m: float = 0.0, out_dir: str | Path | None = None, native: bool = False
    ) -> CSegmenter:
        return cls(compile_shared(generate_c(tree, name, m), out_dir, native=native))

    def segment_into(self, rgb: np.ndarray, sky: np.ndarray, unc: np.ndarray) -> None:
        h, w = rgb.shape[:2]
        rc = self._fn(rgb.ctypes.data, w, h, sky.ctypes.data, unc.ctypes.data)
        if rc != 0:
            raise MemoryError("ssa_segment could not allocate its buffers")

    def segment(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise InputError("image", None, f"expected a uint8 (H, W, 3) RGB array, got {rgb.dtype} {rgb.shape}")
        rgb = np.ascontiguousarray(rgb)
        h, w = rgb.shape[:2]
        sky = np.empty((h, w), np.uint8)
        unc = np.empty((h, w), np.float32)
        self.segment_into(rgb, sky, unc)
        return sky.astype(bool), unc
