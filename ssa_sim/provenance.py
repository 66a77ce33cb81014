"""Which ssa_sim made a result: the package version and the commit it was built from.

The commit is read from git when the package runs from a checkout, else from `_commit.txt`, which
setup.py's build step writes into a built wheel; None when neither is there.
"""

from __future__ import annotations

import functools
import subprocess
from importlib import metadata
from pathlib import Path

_HERE = Path(__file__).resolve().parent


@functools.cache
def version() -> str:
    try:
        return metadata.version("ssa_sim")
    except metadata.PackageNotFoundError:  # run from a checkout that was never installed
        return "0+unknown"


@functools.cache
def commit() -> str | None:
    """The full commit hash, with '-dirty' when the checkout has uncommitted changes to tracked files."""
    try:
        out = subprocess.run(["git", "-C", str(_HERE), "rev-parse", "--show-toplevel", "HEAD"],
                             capture_output=True, text=True, timeout=5, check=True).stdout.split()  # fmt: skip
        if len(out) == 2 and Path(out[0]).resolve() == _HERE.parent:
            dirty = subprocess.run(["git", "-C", out[0], "diff", "--quiet", "HEAD", "--", "ssa_sim"],
                                   capture_output=True, timeout=10).returncode != 0  # fmt: skip
            return out[1] + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    stamp = _HERE / "_commit.txt"
    if stamp.is_file():
        text = stamp.read_text(encoding="utf-8").strip()
        return text or None
    return None


def provenance() -> dict[str, str | None]:
    """The keys results carry: {'ssa_sim_version': ..., 'ssa_sim_commit': ...}."""
    return {"ssa_sim_version": version(), "ssa_sim_commit": commit()}
