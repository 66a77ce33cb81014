"""Compiling a generated C file into a shared library, cached by content (tests, the C backend).

The flags keep floating-point contraction and fast-math off, so the library rounds like numpy.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from ssa_sim.errors import InputError

log = logging.getLogger(__name__)

CFLAGS = ["-std=c99", "-O3", "-ffp-contract=off", "-fno-fast-math", "-shared", "-fPIC"]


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
