"""The C text the generator starts from: the .c templates shipped in cgen/templates/, and exact literals.

The templates are copied into the generated file as they are, after the generator has replaced their
placeholders (`@NAME@`) and kept the `/*@tag*/` sections the plan needs (render._prelude).
"""

from __future__ import annotations

import functools
from importlib import resources

import numpy as np


@functools.cache
def template(name: str) -> str:
    """The text of cgen/templates/<name> (package data)."""
    return resources.files("ssa_sim.vision.cgen").joinpath("templates", name).read_text(encoding="utf-8")


def c_float(x: float) -> str:
    """Exact C99 literal of a float32 value (hex float)."""
    v = float(np.float32(x))
    return "0.0f" if v == 0.0 else f"{v.hex()}f"


def c_double(x: float) -> str:
    """Exact C99 literal of a double (hex float)."""
    return "0.0" if x == 0.0 else float(x).hex()
