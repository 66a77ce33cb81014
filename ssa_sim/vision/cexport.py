"""Export a trained tree AND the features it needs as one portable C99 file.

The generated file defines

    size_t ssa_workspace_bytes(int w, int h);
    int ssa_segment_ws(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out,
                       void *ws, size_t ws_bytes);
    int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out);

`rgb` is row-major interleaved RGB (h * w * 3 bytes); `sky_out` receives 1 (sky) / 0, `uncert_out`
(may be NULL) the leaf's minority-class proportion. `ssa_segment_ws` works in caller-owned memory `ws`
(at least ssa_workspace_bytes(w, h) bytes, one per thread) and allocates nothing: the call for a stream of
frames. `ssa_segment` mallocs and frees that workspace itself. Both return 0, or -2 for an image below
3x3; -3: workspace too small, -1: malloc failed.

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
import threading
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


def tree_c_body(
    tree: J48Tree,
    cond,
    thresholds: np.ndarray | None = None,
    indent: str = "            ",
    pre=None,
    start: int = 0,
) -> str:
    """Nested if/else evaluating the (sub)tree below node `start` for one pixel; `cond(paper_id,
    threshold)` is the C test and `pre(paper_id)` (optional) a C statement to run before it, or None."""
    t = tree.tree_
    thr = t.threshold if thresholds is None else np.asarray(thresholds, np.float32)
    cls, unc = t.leaf_values()
    out: list[str] = []

    def visit(k: int, ind: str) -> None:
        if t.feature[k] < 0:
            out.append(
                f"{ind}sky = {int(cls[k])}; unc = {c_float(unc[k])}; /* leaf {k}: {t.counts[k][0]:.0f}/{t.counts[k][1]:.0f} */"
            )
            return
        fid = tree.feature_ids_[t.feature[k]]
        stmt = pre(fid) if pre is not None else None
        if stmt:
            out.append(f"{ind}{stmt}")
        out.append(f"{ind}if ({cond(fid, float(thr[k]))}) {{ /* f{fid} <= {float(thr[k]):.7g} */")
        visit(int(t.left[k]), ind + "    ")
        out.append(f"{ind}}} else {{")
        visit(int(t.right[k]), ind + "    ")
        out.append(f"{ind}}}")

    visit(start, indent)
    return "\n".join(out)


def generate_c(tree: J48Tree, name: str = "tree", m: float = 0.0, debug_planes: bool = False) -> str:
    """The complete C99 source for `tree` (thresholds shifted by m * sigma when m != 0)."""
    from ssa_sim.vision import cfeatures
    from ssa_sim.vision.tree import shifted_thresholds

    t = tree.tree_
    used = sorted(set(int(tree.feature_ids_[f]) for f in t.feature if f >= 0))
    # Tests on one value per frame at the top are decided once per frame: each subtree below them gets
    # its own row loops and peeled path.
    starts, stack = [], [0]
    while stack:
        k = stack.pop()
        if t.feature[k] >= 0 and int(tree.feature_ids_[t.feature[k]]) in cfeatures.cflight.CONSTANT:
            stack += [int(t.right[k]), int(t.left[k])]
        else:
            starts.append(k)
    paths = {k: _peel_path(tree, k) for k in starts}
    peeled = tuple(sorted({int(tree.feature_ids_[t.feature[k]]) for p in paths.values() for k, _ in p[:-1]}))
    plan = cfeatures.plan(used, debug_planes=debug_planes, planes_for=peeled)
    thr = t.threshold if m == 0.0 else np.asarray(shifted_thresholds(t, tree.feature_sigma_, m), np.float32)
    cls, unc = t.leaf_values()

    def cond(fid, th):
        return cfeatures.condition(plan, fid, th)

    def pre(fid):
        return cfeatures.prepare(plan, fid)

    def build(k: int) -> cfeatures.Walk:
        if k not in paths:  # a per-frame test
            c = cond(int(tree.feature_ids_[t.feature[k]]), float(thr[k]))
            return cfeatures.Walk(split=(c, build(int(t.left[k])), build(int(t.right[k]))))
        walk = cfeatures.Walk(body=tree_c_body(tree, cond, thr, pre=pre, start=k))
        path = paths[k]
        if not path:
            return walk
        # Peel the heaviest leaf (training counts) reached through tests on non-lazy features only: each
        # row gets that leaf's output and, as one vectorised pass, the test at which each pixel leaves the
        # path; the pixels that leave it walk the subtree beside that test, one pass per test (no
        # mispredicted branch per pixel on the tests most pixels end at, none re-tested).
        leaf = path[-1][0]
        terms, stays = [], []
        for j, (n, went_left) in enumerate(path[:-1], start=1):  # code = j where test j is the first left
            c = cond(int(tree.feature_ids_[t.feature[n]]), float(thr[n]))
            terms.append(f"{j} * ({' & '.join([*stays, f'!({c})' if went_left else f'({c})'])})")
            stays.append(f"({c})" if went_left else f"!({c})")
        code, exits, exit_lazy = " + ".join(terms), [], []  # arithmetic, not ?:, so that the loop vectorises
        for n, went_left in path[:-1]:
            other = int(t.right[n] if went_left else t.left[n])
            exits.append(tree_c_body(tree, cond, thr, pre=pre, start=other))
            first = int(tree.feature_ids_[t.feature[other]]) if t.feature[other] >= 0 else None
            exit_lazy.append(pre(first) if first in cfeatures.LAZY else None)
        walk.peel = cfeatures.Peel(
            sky=int(cls[leaf]),
            unc=c_float(unc[leaf]),
            code=code,
            exits=exits,
            exit_lazy=exit_lazy,
            comment=f"peeled leaf {leaf} ({len(exits)} tests): "
            + ", ".join(
                f"f{int(tree.feature_ids_[t.feature[n]])} {'<=' if lt else '>'} {float(thr[n]):.7g}"
                for n, lt in path[:-1]
            ),
        )
        return walk

    walk = build(0)
    return cfeatures.render(
        plan,
        walk,
        comment=f"ssa_sim sky segmenter '{name}' (m = {m}), features {used}",
        debug_planes=debug_planes,
    )


def _peel_path(tree: J48Tree, start: int = 0) -> list[tuple[int, bool]]:
    """[(node, went left), ..., (leaf, _)] from node `start` to the leaf below it with the most training
    samples among those whose path tests only non-lazy features; [] if `start` is a leaf or there is none."""
    from ssa_sim.vision import cfeatures

    t = tree.tree_
    best: list = [0.0, []]

    def visit(k: int, path: list) -> None:
        if t.feature[k] < 0:
            if path and float(t.counts[k].sum()) > best[0]:
                best[0], best[1] = float(t.counts[k].sum()), [*path, (k, True)]
            return
        if int(tree.feature_ids_[t.feature[k]]) in cfeatures.LAZY:
            return
        visit(int(t.left[k]), [*path, (k, True)])
        visit(int(t.right[k]), [*path, (k, False)])

    visit(start, [])
    return best[1]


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


def compile_shared(
    source: str, out_dir: str | Path | None = None, native: bool = False, extra_flags: tuple[str, ...] = ()
) -> Path:
    """Compile C source to a shared library (cached by content hash and flags); returns its path.

    The default flags are portable (no -march: on x86-64 the generated code uses only the SSE2 baseline).
    native=True adds `-march=native` (vector units of this CPU; the float results are unchanged because
    contraction stays off) and falls back to the portable flags if the compiler refuses it. extra_flags
    are appended (e.g. "-DSSA_NO_SIMD" for the plain C path only).
    """
    cc = find_compiler()
    flags = [*CFLAGS, *(["-march=native"] if native else []), *extra_flags]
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
        proc = subprocess.run(
            [cc, *flags, "-o", str(tmp_lib), str(src), "-lm"], capture_output=True, text=True
        )
        if proc.returncode != 0:
            if native:
                log.info("-march=native refused by %s; compiling with portable flags", cc)
                return compile_shared(source, out_dir, native=False, extra_flags=extra_flags)
            raise RuntimeError(f"C compilation failed ({cc}):\n{proc.stderr[-4000:]}")
        os.replace(tmp_lib, lib)
    return lib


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
