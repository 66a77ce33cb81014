"""Onboard camera: intrinsics (camera.py, pure numpy) and the pyrender off-screen renderer.

Importing this package does not import OpenGL; the renderer module does, after PYOPENGL_PLATFORM is set.
"""
