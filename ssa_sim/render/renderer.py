"""Off-screen onboard camera on EGL (Mesa llvmpipe without a GPU), OSMesa on request.

    r = get_renderer(world, CameraModel(), sky="scattered", seed=3)
    frame = r.render(position_enu, roll, pitch, yaw)     # Frame(rgb, sky_mask, depth_m)

Speed trick: the lighting of the sky preset is baked into the vertex colours of a handful of merged
triangle batches (see ssa_sim.render.geometry), drawn with pyrender's FLAT shader (no lighting, no
shadows, one draw call per batch); the sky, clouds, sun and haze are composited in numpy where the
depth buffer says nothing was hit (ssa_sim.render.sky). The sky mask is that same test: ground truth.

pyrender still builds the scene (Primitive formats the vertex data, Texture uploads with its format,
mipmaps and sampler, IntrinsicsCamera gives the projection) and owns the GL context (its EGL/OSMesa
platform, through one OffscreenRenderer); each frame is drawn by ssa_sim.render.gl_lean with a few raw
OpenGL calls. pyrender's own draw of the same scene is the test oracle (tests/render/pyrender_reference.py).

One OpenGL context per process: every Renderer shares the module's single OffscreenRenderer.
"""

from __future__ import annotations

import logging
import os
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

# The platform must be chosen before the first OpenGL import. The user may ask for OSMesa.
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from ssa_sim.errors import InputError, SimulationError  # noqa: E402
from ssa_sim.frames import camera_pose_enu, gl_pose_from_cv  # noqa: E402
from ssa_sim.render.camera import CameraModel  # noqa: E402
from ssa_sim.render.geometry import build_geometry  # noqa: E402
from ssa_sim.render.gl_lean import LeanScene  # noqa: E402
from ssa_sim.render.shadows import bake_shadows, shadow_factor  # noqa: E402
from ssa_sim.render.sky import SkyModel  # noqa: E402
from ssa_sim.render.sky_presets import get_preset  # noqa: E402
from ssa_sim.render.textures import facade_atlas  # noqa: E402

log = logging.getLogger(__name__)
# PyOpenGL announces at INFO level that its optional C accelerator is missing; that is not news.
logging.getLogger("OpenGL.acceleratesupport").setLevel(logging.WARNING)


@dataclass(frozen=True)
class Frame:
    """One camera frame. rgb (H, W, 3) uint8; sky_mask (H, W) bool, True where the ray hit nothing;
    depth_m (H, W) float32, z-depth along the optical axis in metres, inf where sky."""

    rgb: np.ndarray
    sky_mask: np.ndarray
    depth_m: np.ndarray

    @property
    def sky_fraction(self) -> float:
        return float(self.sky_mask.mean())


_OFFSCREEN = None  # the process's one pyrender.OffscreenRenderer


def _import_pyrender():
    """pyrender, or a one-line InputError when the chosen OpenGL platform cannot be loaded."""
    try:
        import pyrender
    except ImportError as exc:
        if "OpenGL" not in str(exc) and "EGL" not in str(exc) and "OSMesa" not in str(exc):
            raise
        platform = os.environ.get("PYOPENGL_PLATFORM")
        hint = {
            "osmesa": "install Mesa's OSMesa (Debian: libosmesa6) or unset it to use EGL",
            "egl": "install Mesa's EGL (Debian: libegl1 libgl1-mesa-dri)",
        }.get(platform, "use egl or osmesa")
        raise InputError(
            "PYOPENGL_PLATFORM",
            None,
            f"OpenGL platform {platform!r} is not available ({exc.args[0]}); {hint}",
        ) from None
    return pyrender


_FORKED_FROM = None  # the pid of the parent whose live GL context this forked process inherited


def _note_fork() -> None:
    global _FORKED_FROM
    if _OFFSCREEN is not None and _FORKED_FROM is None:
        _FORKED_FROM = os.getppid()


os.register_at_fork(after_in_child=_note_fork)


def _offscreen(width: int, height: int):
    global _OFFSCREEN
    if _FORKED_FROM is not None:  # EGL hangs, without a word, on the inherited context or a new one
        raise SimulationError(
            f"this process was forked from process {_FORKED_FROM}, which had already rendered: OpenGL cannot "
            "render here. Start workers with the 'spawn' context (AsyncVectorEnv(..., context='spawn'), "
            "gymnasium.make_vec(..., vector_kwargs={'context': 'spawn'})) or render only in the workers"
        )
    pyrender = _import_pyrender()

    if _OFFSCREEN is None:
        log.debug(
            "creating OffscreenRenderer %dx%d on %s", width, height, os.environ.get("PYOPENGL_PLATFORM")
        )
        _OFFSCREEN = pyrender.OffscreenRenderer(width, height)
    elif (_OFFSCREEN.viewport_width, _OFFSCREEN.viewport_height) != (width, height):
        _OFFSCREEN.viewport_width, _OFFSCREEN.viewport_height = width, height
    return _OFFSCREEN


# a world's triangle batches, shared by its renderers (they differ in sky and camera only)
_GEOMETRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _geometry(world):
    """build_geometry(world), built once per world object (the renderers never modify it)."""
    geom = _GEOMETRY.get(world)
    if geom is None:
        geom = _GEOMETRY[world] = build_geometry(world)
    return geom


_CURRENT = None  # the platform's id of our context when we last made it current


def _make_current(offscreen) -> None:
    """Make the process's context current unless it is (pyrender's EGL make_uncurrent is a no-op,
    so it stays current in the thread that created it, as on the pyrender path)."""
    global _CURRENT
    now = _current_context()
    if _CURRENT is None or now != _CURRENT:
        offscreen._platform.make_current()
        _CURRENT = _current_context()


def _current_context():
    """The current context as a number (EGL gives an int, OSMesa a ctypes pointer); None if none."""
    import ctypes

    from OpenGL import platform

    now = platform.PLATFORM.GetCurrentContext()
    return now if isinstance(now, int) or now is None else ctypes.cast(now, ctypes.c_void_p).value


def _free_lean(lean) -> None:
    """Delete a lean scene's GL objects in the process's context (when its Renderer goes)."""
    if _OFFSCREEN is None or _OFFSCREEN._platform is None:
        return  # the context is gone, and its objects with it
    _make_current(_OFFSCREEN)
    lean.delete()


class Renderer:
    """Renders `world` through `camera` under sky preset `sky` (seeded), with ssa_sim.render.gl_lean."""

    def __init__(self, world, camera: CameraModel | None = None, sky: str = "clear", seed: int = 0):
        pyrender = _import_pyrender()

        self.world = world
        self.camera = camera or CameraModel()
        self.preset = get_preset(sky)
        self.seed = int(seed)
        self.sky = SkyModel(self.preset, self.seed, self.camera)
        geom = _geometry(world)
        self.n_triangles = geom.n_triangles
        p = self.preset
        sun = self.preset.sun_dir_enu.astype(np.float32)
        tint_sun, tint_sky = np.asarray(p.sun_tint, np.float32), np.asarray(p.sky_tint, np.float32)
        prims = []
        self._ground_prim = None  # index of the ground's primitive (one plane, two triangles)
        atlas = facade_atlas(world.seed)
        for name, batch in geom.batches.items():
            if batch.n_triangles == 0:
                continue
            colours = batch.lit_colours(sun, p.sun_light, p.sky_light, tint_sun, tint_sky)
            tex = None
            if name == "ground":
                self._ground_prim = len(prims)
                tex = bake_shadows(
                    geom.ground_map,
                    geom.ground_region,
                    world,
                    sun,
                    shadow_factor(sun, p.sun_light, p.sky_light),
                )
            else:
                tex = atlas
            mat = pyrender.MetallicRoughnessMaterial(
                baseColorFactor=[1.0, 1.0, 1.0, 1.0],
                baseColorTexture=pyrender.Texture(source=tex, source_channels="RGB")
                if tex is not None
                else None,
                doubleSided=(name == "double"),
            )
            prims.append(
                pyrender.Primitive(
                    positions=batch.positions,
                    color_0=colours,
                    indices=batch.indices,
                    texcoord_0=batch.uv if tex is not None else None,
                    material=mat,
                    mode=4,  # GL_TRIANGLES
                )
            )
        c = self.camera
        # pyrender's IntrinsicsCamera uses GL window coordinates, where a pixel's centre is at +0.5;
        # ours (OpenCV) puts it at the integer, hence cx + 0.5 and cy + 0.5.
        cam = pyrender.IntrinsicsCamera(c.fx, c.fy, c.cx + 0.5, c.cy + 0.5, znear=c.near_m, zfar=c.far_m)
        self._prims, self._pr_cam = prims, cam
        self._lean = None  # built on the first lean frame, when the GL context exists
        self._lean_finalizer = None
        log.debug("renderer for %s: %d triangles, sky %s", world.name, self.n_triangles, p.name)

    def render(self, position_enu, roll: float, pitch: float, yaw: float) -> Frame:
        """Frame seen from the body pose (ENU position, radians), through the camera's mount offset/tilt."""
        c = self.camera
        r_wc, pos = camera_pose_enu(
            np.asarray(position_enu, float), roll, pitch, yaw, np.asarray(c.offset_body_m, float), c.tilt_rad
        )
        return self.render_cv_pose(r_wc, pos)

    def render_cv_pose(self, r_world_from_cam: np.ndarray, position) -> Frame:
        """Frame for a camera pose given directly: R (OpenCV camera -> ENU) and the camera position."""
        r = np.asarray(r_world_from_cam, float)
        pos = np.asarray(position, float)
        colour, depth = self._draw_lean(gl_pose_from_cv(r, pos))
        rgb, sky = self.sky.composite(colour, depth, r, pos)
        depth_m = np.where(sky, np.float32(np.inf), depth)
        return Frame(rgb, sky, depth_m)

    def _draw_lean(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Raw colour and linear depth of the lean path (scratch buffers, overwritten next frame)."""
        c = self.camera
        _make_current(_offscreen(c.width, c.height))
        if self._lean is None:
            proj = self._pr_cam.get_projection_matrix(width=c.width, height=c.height)
            # the ground may go last only if pyrender would draw it first (see LeanScene)
            last = 0 if self._ground_prim == 0 else None
            self._lean = LeanScene(
                self._prims, proj, self._pr_cam.znear, self._pr_cam.zfar, c.width, c.height, draw_last=last
            )
            self._lean_finalizer = weakref.finalize(self, _free_lean, self._lean)
            self._lean_finalizer.atexit = False
        # V exactly as pyrender computes it: inv(world pose of the camera node)
        return self._lean.draw(np.linalg.inv(np.dot(pose, np.eye(4))))

    def close(self) -> None:
        """Free this renderer's GL objects now (they are also freed when it is garbage-collected)."""
        if self._lean_finalizer is not None:
            self._lean_finalizer()
            self._lean, self._lean_finalizer = None, None


_CACHE: OrderedDict[tuple, Renderer] = OrderedDict()
_CACHE_SIZE = 4  # a few (world, sky) scenes, each holding its own GPU copy


def get_renderer(world, camera: CameraModel | None = None, sky: str = "clear", seed: int = 0) -> Renderer:
    """The cached Renderer for (world, camera, sky, seed); all share the process's one GL context.

    Worlds loaded from the same file share a renderer (a sweep loading the campus for every run builds
    the scene once); worlds built in memory are told apart by identity. Least recently used beyond
    four are dropped.
    """
    camera = camera or CameraModel()
    wkey = ("file", str(world.source)) if world.source != "<memory>" else ("obj", id(world))
    key = (
        wkey,
        camera.width,
        camera.height,
        camera.hfov_rad,
        camera.tilt_rad,
        camera.offset_body_m,
        camera.near_m,
        camera.far_m,
        sky,
        int(seed),
    )
    r = _CACHE.get(key)
    if r is None or (wkey[0] == "obj" and r.world is not world):
        r = Renderer(world, camera, sky, seed)
        _CACHE[key] = r
    _CACHE.move_to_end(key)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)[1].close()
    return r
