"""pyrender's own draw of a Renderer's scene: the oracle the lean path (ssa_sim.render.gl_lean) must equal.

    ref = reference(renderer)                  # one per Renderer (they share its pyrender Primitives)
    frame = ref.render(position_enu, roll, pitch, yaw)

The same Primitives, camera, sky and GL context as the Renderer; only the draw differs: pyrender's
OffscreenRenderer.render with the FLAT flag, into its (patched) single-sample framebuffer.
"""

from __future__ import annotations

import os
import weakref

import numpy as np

# The platform must be chosen before the first OpenGL import, as ssa_sim.render.renderer does.
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import pyrender  # noqa: E402

from ssa_sim.frames import camera_pose_enu, gl_pose_from_cv  # noqa: E402
from ssa_sim.render.renderer import Frame, Renderer, _offscreen  # noqa: E402


def single_sample_framebuffers() -> None:
    """Make pyrender (0.1.45, pinned) allocate its "multisample" framebuffer with one sample.

    pyrender always renders into a 4x multisampled framebuffer and blits it. We want one sample per
    pixel, at the pixel centre: (a) the ground-truth sky mask must be the depth at the pixel centre
    (blitting a multisampled depth buffer keeps an arbitrary sample, offset from the centre), and
    (b) on llvmpipe multisampling costs ~40 % of the frame time. Real 160x120 cameras alias too.
    The lean path allocates its own single-sample target; this makes pyrender's draw match it.
    """
    import pyrender.renderer as pr

    orig = pr.glRenderbufferStorageMultisample
    if getattr(orig, "_ssa_single_sample", False):
        return

    def single(target, samples, fmt, width, height):
        return orig(target, 0, fmt, width, height)

    single._ssa_single_sample = True
    pr.glRenderbufferStorageMultisample = single


class PyrenderReference:
    """A pyrender Scene of `renderer`'s Primitives and camera, drawn by pyrender, composited by its sky."""

    def __init__(self, renderer: Renderer):
        self.renderer = renderer
        self.scene = pyrender.Scene(bg_color=[0.0, 0.0, 0.0, 0.0], ambient_light=[1.0, 1.0, 1.0])
        self.scene.add(pyrender.Mesh(renderer._prims))
        self.cam_node = self.scene.add(renderer._pr_cam, pose=np.eye(4))
        self.flags = pyrender.RenderFlags.FLAT

    def render(self, position_enu, roll: float, pitch: float, yaw: float) -> Frame:
        """As Renderer.render: the body pose through the camera's mount offset and tilt."""
        c = self.renderer.camera
        r_wc, pos = camera_pose_enu(
            np.asarray(position_enu, float), roll, pitch, yaw, np.asarray(c.offset_body_m, float), c.tilt_rad
        )
        return self.render_cv_pose(r_wc, pos)

    def render_cv_pose(self, r_world_from_cam: np.ndarray, position) -> Frame:
        r = np.asarray(r_world_from_cam, float)
        pos = np.asarray(position, float)
        colour, depth = self.draw(gl_pose_from_cv(r, pos))
        rgb, sky = self.renderer.sky.composite(colour, depth, r, pos)
        depth_m = np.where(sky, np.float32(np.inf), depth)
        return Frame(rgb, sky, depth_m)

    def draw(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """pyrender's raw colour and linear depth for the GL camera pose `pose` (4x4)."""
        c = self.renderer.camera
        gl = _offscreen(c.width, c.height)
        single_sample_framebuffers()
        self.scene.set_pose(self.cam_node, pose)
        return gl.render(self.scene, flags=self.flags)


# One reference per Renderer: a second pyrender Mesh of the same Primitives would bind them twice.
_REFERENCES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def reference(renderer: Renderer) -> PyrenderReference:
    ref = _REFERENCES.get(renderer)
    if ref is None:
        ref = _REFERENCES[renderer] = PyrenderReference(renderer)
    return ref
