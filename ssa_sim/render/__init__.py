"""Onboard camera: intrinsics (camera.py, pure numpy) and the off-screen renderer (renderer.py).

Importing this package does not import OpenGL; `get_renderer`, `Renderer` and `Frame` are loaded from
ssa_sim.render.renderer on first use (which sets PYOPENGL_PLATFORM to egl unless it is set).
"""

from __future__ import annotations

_LAZY = ("get_renderer", "Renderer", "Frame")


def __getattr__(name: str):
    if name in _LAZY:
        from ssa_sim.render import renderer

        return getattr(renderer, name)
    raise AttributeError(f"module 'ssa_sim.render' has no attribute {name!r}")
