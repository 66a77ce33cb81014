"""The lean frame path: a pyrender-built scene drawn with a handful of raw OpenGL calls per frame.

pyrender (0.1.45) spends most of a 160x120 frame in Python: per primitive it looks every uniform up
by name, sets the material, binds buffers and state, all through PyOpenGL's wrappers (~0.8 us and a
glGetError each), then blits and reads the framebuffer into fresh arrays and linearises the depth
with boolean-indexed temporaries. Here the same data is drawn with the same shader program:

- one vertex buffer (every batch's positions, uv, colours interleaved as pyrender lays them out),
  one index buffer, one vertex array object, one program (pyrender's own FLAT shaders and defines);
- per frame: the view matrix (the only uniform that changes), the fixed GL state, one glDrawElements
  per batch (the ground's texture, the facade atlas, two-sided meshes: 2-3 draws), and two
  glReadPixels (depth as float, colour as RGBA) into preallocated buffers (rows top-down with
  GL_MESA_pack_invert when offered);
- every per-frame call goes through ctypes function pointers from the platform's GetProcAddress,
  skipping PyOpenGL's argument conversion and per-call error check; one glGetError per frame.

The images are bit-identical to pyrender's: the same vertices in the same order, the same shader,
the same single-sample RGBA8 / DEPTH_COMPONENT24 targets (the test oracle patches pyrender's
multisample buffer to one sample, and its blit of it is a copy), the same textures (uploaded by
pyrender.Texture itself) and the depth linearised with the same float32 operations, in place.
tests/render/test_lean_renderer.py compares both paths pixel for pixel (tests/render/pyrender_reference.py).
"""

from __future__ import annotations

import ctypes
import logging

import cv2
import numpy as np

log = logging.getLogger(__name__)

# GL enums used per frame (GL 4.5 core values)
GL_FRAMEBUFFER = 0x8D40
GL_RENDERBUFFER = 0x8D41
GL_COLOR_ATTACHMENT0 = 0x8CE0
GL_DEPTH_ATTACHMENT = 0x8D00
GL_FRAMEBUFFER_COMPLETE = 0x8CD5
GL_DEPTH_TEST = 0x0B71
GL_CULL_FACE = 0x0B44
GL_BLEND = 0x0BE2
GL_SCISSOR_TEST = 0x0C11
GL_LESS = 0x0201
GL_LEQUAL = 0x0203
GL_BACK = 0x0405
GL_FRONT_AND_BACK = 0x0408
GL_FILL = 0x1B02
GL_ONE = 1
GL_ZERO = 0
GL_COLOR_BUFFER_BIT = 0x4000
GL_DEPTH_BUFFER_BIT = 0x0100
GL_TRIANGLES = 0x0004
GL_UNSIGNED_INT = 0x1405
GL_UNSIGNED_BYTE = 0x1401
GL_FLOAT = 0x1406
GL_RGB = 0x1907
GL_RGBA = 0x1908
GL_DEPTH_COMPONENT = 0x1902
GL_DEPTH_COMPONENT24 = 0x81A6
GL_TEXTURE0 = 0x84C0
GL_TEXTURE_2D = 0x0DE1
GL_PACK_ALIGNMENT = 0x0D05
GL_PACK_INVERT_MESA = 0x8758
GL_ARRAY_BUFFER = 0x8892
GL_ELEMENT_ARRAY_BUFFER = 0x8893
GL_STATIC_DRAW = 0x88E4
GL_TRUE = 1


_u, _i, _f, _d, _p, _b = (
    ctypes.c_uint,
    ctypes.c_int,
    ctypes.c_float,
    ctypes.c_double,
    ctypes.c_void_p,
    ctypes.c_ubyte,
)
# name -> (restype, argtypes) of the functions called every frame
_SIGNATURES = {
    "glBindFramebuffer": (None, (_u, _u)),
    "glViewport": (None, (_i, _i, _i, _i)),
    "glEnable": (None, (_u,)),
    "glDisable": (None, (_u,)),
    "glDepthMask": (None, (_b,)),
    "glDepthFunc": (None, (_u,)),
    "glDepthRange": (None, (_d, _d)),
    "glBlendFunc": (None, (_u, _u)),
    "glPolygonMode": (None, (_u, _u)),
    "glCullFace": (None, (_u,)),
    "glClearColor": (None, (_f, _f, _f, _f)),
    "glClear": (None, (_u,)),
    "glUseProgram": (None, (_u,)),
    "glUniformMatrix4fv": (None, (_i, _i, _b, _p)),
    "glBindVertexArray": (None, (_u,)),
    "glActiveTexture": (None, (_u,)),
    "glBindTexture": (None, (_u, _u)),
    "glDrawElements": (None, (_u, _i, _u, _p)),
    "glPixelStorei": (None, (_u, _i)),
    "glReadPixels": (None, (_i, _i, _i, _i, _u, _u, _p)),
    "glGetError": (_u, ()),
}


class _RawGL:
    """ctypes entry points of the per-frame GL functions, resolved once through the platform."""

    def __init__(self) -> None:
        from OpenGL import platform

        pl = platform.PLATFORM
        for name, (res, args) in _SIGNATURES.items():
            addr = pl.getExtensionProcedure(name.encode())
            if not addr:
                raise RuntimeError(f"OpenGL function {name} is not available on this platform")
            setattr(self, name, ctypes.CFUNCTYPE(res, *args)(addr))


_RAW: _RawGL | None = None


def raw_gl() -> _RawGL:
    global _RAW
    if _RAW is None:
        _RAW = _RawGL()
    return _RAW


def has_extension(name: str) -> bool:
    from OpenGL import GL

    n = int(GL.glGetIntegerv(GL.GL_NUM_EXTENSIONS))
    return any(GL.glGetStringi(GL.GL_EXTENSIONS, i) == name.encode() for i in range(n))


class LeanScene:
    """GPU copy of a list of pyrender Primitives, drawn with raw GL. Create and use with the context current.

    `primitives` are drawn in order (the order pyrender draws them: ties of the depth test resolve
    the same way); each must be textured, vertex-coloured triangles with a MetallicRoughnessMaterial,
    as ssa_sim.render.renderer builds them. `projection` is the 4x4 GL projection (float64) of the
    pyrender camera; `znear`, `zfar` its clip planes (m).

    `draw_last`: index of a primitive that pyrender draws first and whose triangles never overlap
    one another on screen (the ground: one plane, two triangles). It is drawn last with GL_LEQUAL
    instead, which gives the same pixels (see docs/profile.md) and shades only its visible part;
    in the rare view where its far corner nears the far plane, it is drawn first as pyrender does.
    """

    def __init__(
        self,
        primitives,
        projection: np.ndarray,
        znear: float,
        zfar: float,
        width: int,
        height: int,
        draw_last: int | None = None,
    ):
        import pyrender
        from OpenGL import GL
        from pyrender.shader_program import ShaderProgram

        self.width, self.height = int(width), int(height)
        self.znear, self.zfar = float(znear), float(zfar)
        self._gl = raw_gl()
        self._buffers: list[int] = []
        self._textures: list[pyrender.Texture] = []
        self._deleted = False

        # ---- one interleaved vertex buffer, one index buffer, in draw order --------------------
        verts, idx, draws, n_vert, n_idx = [], [], [], 0, 0
        tex_by_source: dict[int, int] = {}
        for prim in primitives:
            if (
                prim.mode != GL_TRIANGLES
                or prim.texcoord_0 is None
                or prim.color_0 is None
                or prim.indices is None
            ):
                raise ValueError("the lean path draws indexed, textured, vertex-coloured triangles only")
            if prim.normals is not None or prim.tangents is not None or prim.texcoord_1 is not None:
                raise ValueError("the lean path's vertex layout has no normals, tangents or second uv set")
            mat = prim.material
            tex = mat.baseColorTexture
            if (
                tex is None
                or not isinstance(mat, pyrender.MetallicRoughnessMaterial)
                or mat.alphaMode == "BLEND"
            ):
                raise ValueError(
                    "the lean path draws opaque, base-colour-textured metallic-roughness materials only"
                )
            if not np.array_equal(np.asarray(mat.baseColorFactor, np.float32), np.ones(4, np.float32)):
                raise ValueError("the lean path draws base colour factor (1, 1, 1, 1) only")
            # pyrender's layout: position(3), texcoord_0(2), color_0(4), float32, interleaved
            verts.append(np.hstack((prim.positions, prim.texcoord_0, prim.color_0)).astype(np.float32))
            ind = np.asarray(prim.indices).reshape(-1).astype(np.uint32) + np.uint32(n_vert)
            idx.append(ind)
            key = id(tex)
            if key not in tex_by_source:
                # pyrender's own upload (same format, mipmaps and sampler) of our own copy: pyrender
                # deletes the textures it uploaded when it draws another scene
                own = pyrender.Texture(
                    source=tex.source, source_channels=tex.source_channels, sampler=tex.sampler
                )
                own._add_to_context()
                self._textures.append(own)
                tex_by_source[key] = own._texid
            draws.append((tex_by_source[key], bool(mat.doubleSided), ind.size, 4 * n_idx))
            n_vert += len(prim.positions)
            n_idx += ind.size
        self.n_draws = len(draws)
        # (texture, two-sided, index count, byte offset, depth function) in drawing order
        order = [(*d, GL_LESS) for d in draws]
        if draw_last is not None:
            # drawn first with LESS, it wins every depth tie; drawn last with LEQUAL it still does,
            # and the early depth test now skips its fragments hidden behind what came before
            order.append((*draws[draw_last], GL_LEQUAL))
            del order[draw_last]
        self._draw_order = order
        self._order_first = [(*d, GL_LESS) for d in draws]  # pyrender's order, when deferring is unsafe
        self._last_vertices = (
            np.asarray(primitives[draw_last].positions, np.float64) if draw_last is not None else None
        )
        self.deferred_frames = 0  # frames drawn with the deferred order (for tests and profiles)
        vdata = np.ascontiguousarray(np.concatenate(verts).reshape(-1))
        idata = np.ascontiguousarray(np.concatenate(idx))

        self._vao = int(GL.glGenVertexArrays(1))
        GL.glBindVertexArray(self._vao)
        vbo, ibuf, mbuf = (int(b) for b in GL.glGenBuffers(3))
        self._buffers += [vbo, ibuf, mbuf]
        GL.glBindBuffer(GL_ARRAY_BUFFER, vbo)
        GL.glBufferData(GL_ARRAY_BUFFER, vdata.nbytes, vdata, GL_STATIC_DRAW)
        stride = 4 * 9
        for loc, (size, off) in enumerate(((3, 0), (2, 3), (4, 5))):
            GL.glVertexAttribPointer(loc, size, GL_FLOAT, False, stride, ctypes.c_void_p(4 * off))
            GL.glEnableVertexAttribArray(loc)
        # the shader's per-instance model matrix (inst_m), identity, as pyrender supplies it
        eye = np.ascontiguousarray(np.eye(4, dtype=np.float32).reshape(-1))
        GL.glBindBuffer(GL_ARRAY_BUFFER, mbuf)
        GL.glBufferData(GL_ARRAY_BUFFER, eye.nbytes, eye, GL_STATIC_DRAW)
        for i in range(4):
            GL.glEnableVertexAttribArray(3 + i)
            GL.glVertexAttribPointer(3 + i, 4, GL_FLOAT, False, 64, ctypes.c_void_p(16 * i))
            GL.glVertexAttribDivisor(3 + i, 1)
        GL.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibuf)
        GL.glBufferData(GL_ELEMENT_ARRAY_BUFFER, idata.nbytes, idata, GL_STATIC_DRAW)
        GL.glBindVertexArray(0)

        # ---- pyrender's FLAT program with the defines it would choose for these primitives ------
        import os

        shader_dir = os.path.join(os.path.dirname(pyrender.__file__), "shaders")
        defines = {
            "TEXCOORD_0_LOC": 1,
            "COLOR_0_LOC": 2,
            "INST_M_LOC": 3,
            "MAX_DIRECTIONAL_LIGHTS": 0,
            "MAX_SPOT_LIGHTS": 0,
            "MAX_POINT_LIGHTS": 0,
            "HAS_BASE_COLOR_TEX": 1,
            "USE_METALLIC_MATERIAL": 1,
        }
        self._program = ShaderProgram(
            os.path.join(shader_dir, "flat.vert"), os.path.join(shader_dir, "flat.frag"), None, defines
        )
        self._program._add_to_context()
        pid = self._program._program_id
        GL.glUseProgram(pid)
        self._loc_v = GL.glGetUniformLocation(pid, "V")
        loc_p, loc_m = GL.glGetUniformLocation(pid, "P"), GL.glGetUniformLocation(pid, "M")
        loc_bc = GL.glGetUniformLocation(pid, "material.base_color_factor")
        loc_tex = GL.glGetUniformLocation(pid, "material.base_color_texture")
        if min(self._loc_v, loc_p, loc_m, loc_bc, loc_tex) < 0:
            raise RuntimeError("pyrender's flat shader lacks a uniform the lean path sets")
        # set once: they never change (uniforms are per-program state)
        GL.glUniformMatrix4fv(loc_p, 1, GL_TRUE, np.asarray(projection, np.float64).astype(np.float32))
        GL.glUniformMatrix4fv(loc_m, 1, GL_TRUE, np.eye(4, dtype=np.float32))
        GL.glUniform4fv(loc_bc, 1, np.ones(4, np.float32))
        GL.glUniform1i(loc_tex, 0)
        GL.glUseProgram(0)

        # ---- single-sample RGBA8 + DEPTH_COMPONENT24 target, like pyrender's (patched) one ------
        self._rbos = [int(r) for r in GL.glGenRenderbuffers(2)]
        GL.glBindRenderbuffer(GL_RENDERBUFFER, self._rbos[0])
        GL.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA, self.width, self.height)
        GL.glBindRenderbuffer(GL_RENDERBUFFER, self._rbos[1])
        GL.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, self.width, self.height)
        self._fbo = int(GL.glGenFramebuffers(1))
        GL.glBindFramebuffer(GL_FRAMEBUFFER, self._fbo)
        GL.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, self._rbos[0])
        GL.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, self._rbos[1])
        status = GL.glCheckFramebufferStatus(GL_FRAMEBUFFER)
        GL.glBindFramebuffer(GL_FRAMEBUFFER, 0)
        if status != GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"lean render target incomplete (status 0x{int(status):x})")

        # ---- preallocated read-back buffers and the depth constants -----------------------------
        h, w = self.height, self.width
        self._invert = has_extension("GL_MESA_pack_invert")
        self._raw_depth = np.empty((h, w), np.float32)
        self._raw_rgb = np.empty((h, w, 3), np.uint8)
        self._raw_rgba = np.empty((h, w, 4), np.uint8)
        self._depth = np.empty((h, w), np.float32)
        self._is_far = np.empty((h, w), bool)
        self._view = np.empty((4, 4), np.float32)
        self._p_depth = self._raw_depth.ctypes.data_as(ctypes.c_void_p)
        self._p_rgba = self._raw_rgba.ctypes.data_as(ctypes.c_void_p)
        self._p_view = self._view.ctypes.data_as(ctypes.c_void_p)
        n, f = self.znear, self.zfar
        # pyrender's expression 2 n f / (f + n - d (f - n)) with its Python-float constants, each
        # rounded to float32 as numpy does when it meets a float32 array
        self._k_num, self._k_sum, self._k_diff = np.float32(2.0 * n * f), np.float32(f + n), np.float32(f - n)
        log.debug(
            "lean scene: %d vertices, %d indices, %d draws, pack_invert %s",
            n_vert,
            n_idx,
            self.n_draws,
            self._invert,
        )

    def draw(self, view: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Draw with the 4x4 world-to-camera matrix `view` (GL convention, float64, row-major).

        Returns (rgb (H, W, 3) uint8, z-depth (H, W) float32 in metres, 0 where nothing was hit),
        rows top-down. Both are this scene's buffers, overwritten by the next draw: copy to keep.
        """
        g = self._gl
        self._view[...] = view  # the float32 that pyrender's set_uniform would send
        g.glBindFramebuffer(GL_FRAMEBUFFER, self._fbo)
        g.glViewport(0, 0, self.width, self.height)
        # the whole fixed state, every frame: pyrender (the tests' oracle) may share this context
        g.glEnable(GL_DEPTH_TEST)
        g.glDepthMask(1)
        g.glDepthRange(0.0, 1.0)
        g.glEnable(GL_BLEND)
        g.glBlendFunc(GL_ONE, GL_ZERO)
        g.glPolygonMode(GL_FRONT_AND_BACK, GL_FILL)
        g.glCullFace(GL_BACK)
        g.glDisable(GL_SCISSOR_TEST)
        g.glClearColor(0.0, 0.0, 0.0, 0.0)
        g.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
        g.glUseProgram(self._program._program_id)
        g.glUniformMatrix4fv(self._loc_v, 1, GL_TRUE, self._p_view)
        g.glBindVertexArray(self._vao)
        g.glActiveTexture(GL_TEXTURE0)
        bound = None
        order = self._draw_order if self._can_defer(view) else self._order_first
        self.deferred_frames += order is self._draw_order and self._last_vertices is not None
        for tex, two_sided, count, offset, depth_func in order:
            if tex != bound:
                g.glBindTexture(GL_TEXTURE_2D, tex)
                bound = tex
            (g.glDisable if two_sided else g.glEnable)(GL_CULL_FACE)
            g.glDepthFunc(depth_func)
            g.glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, offset)
        g.glPixelStorei(GL_PACK_ALIGNMENT, 4)
        if self._invert:
            g.glPixelStorei(GL_PACK_INVERT_MESA, 1)
        g.glReadPixels(0, 0, self.width, self.height, GL_DEPTH_COMPONENT, GL_FLOAT, self._p_depth)
        # RGBA is a plain copy in Mesa; RGB is repacked per pixel (~25 us slower at 160 x 120)
        g.glReadPixels(0, 0, self.width, self.height, GL_RGBA, GL_UNSIGNED_BYTE, self._p_rgba)
        if self._invert:
            g.glPixelStorei(GL_PACK_INVERT_MESA, 0)  # pyrender's reads expect bottom-up rows
        g.glBindVertexArray(0)
        g.glUseProgram(0)
        g.glBindFramebuffer(GL_FRAMEBUFFER, 0)
        err = g.glGetError()
        if err:
            raise RuntimeError(f"OpenGL error 0x{err:x} in the lean frame path")
        cv2.cvtColor(self._raw_rgba, cv2.COLOR_RGBA2RGB, dst=self._raw_rgb)
        raw, rgb = self._raw_depth, self._raw_rgb
        if not self._invert:
            raw, rgb = raw[::-1], rgb[::-1]
        # pyrender's linearisation, same float32 operations in the same order, into one buffer
        d = self._depth
        np.equal(raw, np.float32(1.0), out=self._is_far)
        np.multiply(raw, np.float32(2.0), out=d)
        np.subtract(d, np.float32(1.0), out=d)
        np.multiply(d, self._k_diff, out=d)
        np.subtract(self._k_sum, d, out=d)
        np.divide(self._k_num, d, out=d)
        d[self._is_far] = 0.0
        return (rgb if self._invert else np.ascontiguousarray(rgb)), d

    def _can_defer(self, view: np.ndarray) -> bool:
        """Whether drawing the `draw_last` primitive last gives the same pixels for this view.

        It does when none of its fragments can reach the cleared depth 1.0 (where LESS against
        the clear value fails and LEQUAL passes): its farthest vertex, which bounds the depth of
        every fragment, must stay well inside the far plane (16 depth quanta of 24 bits).
        """
        if self._last_vertices is None:
            return True
        rot, t = view[:3, :3], view[:3, 3]
        cam = -rot.T @ t
        d = float(np.sqrt(((self._last_vertices - cam) ** 2).sum(axis=1).max()))
        n, f = self.znear, self.zfar
        if d <= n:
            return True
        z_window = 0.5 * ((f + n) / (f - n) - 2.0 * f * n / ((f - n) * d)) + 0.5
        return z_window < 1.0 - 16.0 / (2**24 - 1)

    def delete(self) -> None:
        """Free the GL objects (the context must be current)."""
        if self._deleted:
            return
        from OpenGL import GL

        self._deleted = True
        GL.glDeleteFramebuffers(1, [self._fbo])
        GL.glDeleteRenderbuffers(len(self._rbos), self._rbos)
        GL.glDeleteBuffers(len(self._buffers), self._buffers)
        GL.glDeleteVertexArrays(1, [self._vao])
        for t in self._textures:
            t.delete()
        self._program.delete()
