"""Where a camera frame's time goes, on the lean frame path the simulation uses (docs/profile.md).

    LP_NUM_THREADS=1 taskset -c 0 python -m ssa_sim.tools.gl_profile [--frames 300] [--repeats 5] [--cprofile]

Frames are those of `bench render` (campus, scattered sky, the fly-through path). Times are process
CPU time (all threads, so llvmpipe's rasteriser thread counts; waiting for a busy core does not),
the minimum over repeats, in ms per frame. Stages: `gl` = the scene drawn and read back (the lean
path's draw), `sky` = SkyModel.composite, `rest` = pose matrices and the Frame. `gl` is further split
by GL call group. pyrender's own draw is no longer shipped (it is the tests' oracle,
tests/render/pyrender_reference.py), so the "before" column of docs/profile.md is not re-measured here.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import time

import numpy as np

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


def _min_ms(fn, n: int, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return 1e3 * best / n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cprofile", action="store_true", help="also print cProfile's top functions")
    args = ap.parse_args(argv)

    from ssa_sim.frames import camera_pose_enu, gl_pose_from_cv
    from ssa_sim.render import gl_lean
    from ssa_sim.render.flight_path import DEFAULT_WORLD, flight_path
    from ssa_sim.render.renderer import Renderer, _make_current, _offscreen
    from ssa_sim.world import load_world

    world = load_world(DEFAULT_WORLD)
    r = Renderer(world, sky="scattered", seed=0)
    c = r.camera
    poses = flight_path(args.frames / 30.0)
    cv = [
        camera_pose_enu(np.asarray(p, float), a, b, y, np.asarray(c.offset_body_m, float), c.tilt_rad)
        for p, a, b, y in poses
    ]
    gl_poses = [gl_pose_from_cv(rw, pos) for rw, pos in cv]
    n = len(poses)
    for p, a, b, y in poses[:30]:  # warm-up: shaders, uploads
        r.render(p, a, b, y)
    off = _offscreen(c.width, c.height)
    colour, depth = r._draw_lean(gl_poses[0])
    colour, depth = colour.copy(), depth.copy()

    def gl_lean_path():
        for pose in gl_poses:
            r._draw_lean(pose)

    def sky():
        for rw, pos in cv:
            r.sky.composite(colour, depth, rw, pos)

    def full():
        for p, a, b, y in poses:
            r.render(p, a, b, y)

    rows = {
        "frame, lean path": _min_ms(full, n, args.repeats),
        "gl, lean path": _min_ms(gl_lean_path, n, args.repeats),
        "sky composite": _min_ms(sky, n, args.repeats),
    }
    # the lean path's GL time by call group (same calls as LeanScene.draw, timed in between)
    lean = r._lean
    g = lean._gl
    groups = np.zeros(4)

    def lean_split():
        for pose in gl_poses:
            _make_current(off)
            t0 = time.process_time()
            view = np.linalg.inv(np.dot(pose, np.eye(4)))
            lean._view[...] = view
            g.glBindFramebuffer(gl_lean.GL_FRAMEBUFFER, lean._fbo)
            g.glViewport(0, 0, lean.width, lean.height)
            g.glEnable(gl_lean.GL_DEPTH_TEST)
            g.glClear(gl_lean.GL_COLOR_BUFFER_BIT | gl_lean.GL_DEPTH_BUFFER_BIT)
            g.glUseProgram(lean._program._program_id)
            g.glUniformMatrix4fv(lean._loc_v, 1, gl_lean.GL_TRUE, lean._p_view)
            g.glBindVertexArray(lean._vao)
            g.glActiveTexture(gl_lean.GL_TEXTURE0)
            t1 = time.process_time()
            order = lean._draw_order if lean._can_defer(view) else lean._order_first
            for tex, two_sided, count, offset, depth_func in order:
                g.glBindTexture(gl_lean.GL_TEXTURE_2D, tex)
                (g.glDisable if two_sided else g.glEnable)(gl_lean.GL_CULL_FACE)
                g.glDepthFunc(depth_func)
                g.glDrawElements(gl_lean.GL_TRIANGLES, count, gl_lean.GL_UNSIGNED_INT, offset)
            t2 = time.process_time()
            if lean._invert:
                g.glPixelStorei(gl_lean.GL_PACK_INVERT_MESA, 1)
            g.glReadPixels(
                0, 0, lean.width, lean.height, gl_lean.GL_DEPTH_COMPONENT, gl_lean.GL_FLOAT, lean._p_depth
            )
            t3 = time.process_time()
            g.glReadPixels(
                0, 0, lean.width, lean.height, gl_lean.GL_RGBA, gl_lean.GL_UNSIGNED_BYTE, lean._p_rgba
            )
            if lean._invert:
                g.glPixelStorei(gl_lean.GL_PACK_INVERT_MESA, 0)
            g.glBindVertexArray(0)
            t4 = time.process_time()
            groups[:] += (t1 - t0, t2 - t1, t3 - t2, t4 - t3)

    lean_split()
    groups[:] = 0
    lean_split()
    split = {
        "  lean: state, clear, uniform (+ V)": groups[0],
        "  lean: glDrawElements (llvmpipe vertex stage, binning)": groups[1],
        "  lean: read depth (waits for rasterisation, shading)": groups[2],
        "  lean: read colour": groups[3],
    }
    print(
        f"{n} frames of bench render's path, {c.width}x{c.height}, sky scattered; "
        f"LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', '(unset)')}; load {os.getloadavg()[0]:.2f}"
    )
    for k, v in rows.items():
        print(f"{k:58s} {v:7.3f} ms CPU per frame")
    for k, v in split.items():
        print(f"{k:58s} {1e3 * v / n:7.3f} ms CPU per frame")
    if args.cprofile:
        pr = cProfile.Profile()
        pr.enable()
        full()
        pr.disable()
        s = io.StringIO()
        pstats.Stats(pr, stream=s).sort_stats("tottime").print_stats(12)
        print(f"---- cProfile, lean path, {n} frames (tottime) ----")
        print("\n".join(line for line in s.getvalue().splitlines() if line.strip())[:4000])
    r.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
