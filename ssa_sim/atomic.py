"""Atomic writing of result files and folders: readers never see a half-written result.

Signals: `install_signal_handlers` (called by the CLI) turns SIGINT and SIGTERM into `Interrupted`, an
exception, so the temporary file or folder being written is removed on the way out. A signal that
arrives while a result is being renamed into place waits until the rename is done, so a result is
either complete or absent. Later signals during the unwinding are ignored (the first one already ends
the process). A library that swallows the exception (a bare `except:`) cannot lose the signal:
`raise_if_interrupted` raises it again; a run calls it once per camera frame and before its commit, a
sweep once per finished run. (Not in every commit: the unwinding itself writes, e.g. a sweep's manifest.)
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path

from ssa_sim.errors import Interrupted

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_state = {"depth": 0, "pending": None, "raised": None}  # raised: the signal number once raised


def _on_signal(signum: int, frame) -> None:
    if _state["raised"] is not None:
        return  # already unwinding from the first signal
    if _state["depth"] > 0:
        _state["pending"] = signum  # mid-rename: raise when the rename is done
        return
    _state["raised"] = signum
    raise Interrupted(signum)


def raise_if_interrupted() -> None:
    """Raise Interrupted again if a signal already raised it: it was swallowed on its way out."""
    if _state["raised"] is not None:
        raise Interrupted(_state["raised"])


def install_signal_handlers() -> None:
    """SIGINT / SIGTERM raise Interrupted in the main thread (no-op when called from another thread)."""
    if threading.current_thread() is not threading.main_thread():
        return
    _state.update(depth=0, pending=None, raised=None)
    for s in _SIGNALS:
        signal.signal(s, _on_signal)


@contextlib.contextmanager
def _no_interrupt() -> Iterator[None]:
    """Defer SIGINT / SIGTERM (as handled above) until the block is done; main thread only."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
    if _state["depth"] == 0 and _state["pending"] is not None:
        signum, _state["pending"] = _state["pending"], None
        _state["raised"] = signum
        raise Interrupted(signum)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _mkstemp(path: Path, suffix: str) -> tuple[int, str]:
    """mkstemp beside `path`, with the permissions an ordinary open() would give (mkstemp uses 0600)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=suffix, dir=path.parent)
    os.chmod(tmp, 0o666 & ~_umask())
    return fd, tmp


def _mkdtemp(path: Path, suffix: str) -> Path:
    """mkdtemp beside `path`, with the permissions an ordinary mkdir() would give (mkdtemp uses 0700)."""
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent))
    os.chmod(tmp, 0o777 & ~_umask())
    return tmp


def write_bytes(path: str | Path, data: bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = None
    try:
        with _no_interrupt():  # created and named, or not created
            fd, tmp = _mkstemp(path, ".tmp")
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        with _no_interrupt():
            os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        raise


def write_text(path: str | Path, text: str) -> None:
    write_bytes(path, text.encode("utf-8"))


@contextlib.contextmanager
def atomic_file(path: str | Path, suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path beside `path` (same suffix, so writers pick the format); rename on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = None
    try:
        with _no_interrupt():
            fd, tmp = _mkstemp(path, suffix or path.suffix)
            os.close(fd)
        yield Path(tmp)
        with _no_interrupt():
            os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_dir(path: str | Path, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary folder beside `path`; on success it replaces `path` in one rename.

    On an exception the temporary folder is removed and `path` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = None
    try:
        with _no_interrupt():
            tmp = _mkdtemp(path, ".tmp")
        yield tmp
        with _no_interrupt():  # the old result is swapped for the new one, never neither
            if path.exists():
                if not overwrite:
                    raise FileExistsError(path)
                old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=path.parent))
                os.replace(path, old / "x")
                os.replace(tmp, path)
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        raise
