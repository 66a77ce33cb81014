"""Projection of the horizon line into the camera image from pitch and roll (paper section 4.1).

A pixel (u, v) looks along the camera-frame ray r = K^-1 [u, v, 1]^T. Its ray is horizontal in the world
when n . r = 0, with n the world up direction expressed in the camera frame; it looks above the horizon
when n . r > 0. Since r has a third component of 1, n . r = a u + b v + c is affine in (u, v): the
horizon is a straight line in the (undistorted, pinhole) image. Yaw does not change n, so it is ignored.

For a camera without tilt the line's angle in the image equals the roll (right wing down turns the horizon
counter-clockwise as seen in the image), and pitching up by theta moves it down by fy * tan(theta) px.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ssa_sim.frames import rot_body_from_camera, rot_enu_from_body
from ssa_sim.render.camera import CameraModel

_EPS = 1e-9


def up_in_camera(camera: CameraModel, roll_rad: float, pitch_rad: float) -> np.ndarray:
    """(3,) world up (ENU z) in the OpenCV camera frame, for the given body attitude and camera tilt."""
    r_world_from_cam = rot_enu_from_body(roll_rad, pitch_rad, 0.0) @ rot_body_from_camera(camera.tilt_rad)
    return r_world_from_cam[2, :].copy()  # = R^T @ [0, 0, 1]


@dataclass(frozen=True)
class HorizonLine:
    """The horizon in pixel coordinates (u right, v down, pixel centres at integers).

    up_cam: (3,) world up in the camera frame.
    coeffs: (a, b, c) with a u + b v + c = n . K^-1 [u, v, 1]; > 0 above the horizon (unnormalised).
    normal_px: (2,) unit image-plane normal pointing to the sky side; NaN when at infinity.
    tangent_px: (2,) unit direction along the horizon, (1, 0) for level flight; NaN when at infinity.
    foot_px: (2,) where the orthogonal through the image centre (principal point) meets the horizon;
        the centre of the earth-frame bins (relative yaw 0). NaN when at infinity.
    angle_rad: angle of the line in the image, counter-clockwise as seen (= roll without tilt).
    at_infinity: the camera looks straight up or down: no pixel ray is horizontal; then every pixel is
        above (sky_everywhere) or below the horizon.
    """

    up_cam: np.ndarray
    coeffs: tuple[float, float, float]
    normal_px: np.ndarray
    tangent_px: np.ndarray
    foot_px: np.ndarray
    angle_rad: float
    at_infinity: bool
    sky_everywhere: bool
    width: int
    height: int

    def signed_distance_px(self, u: np.ndarray | float, v: np.ndarray | float) -> np.ndarray | float:
        """Distance of (u, v) from the line in pixels, positive above the horizon."""
        a, b, c = self.coeffs
        norm = math.hypot(a, b)
        if norm < _EPS:
            return np.sign(c) * np.inf + 0.0 * np.asarray(u, dtype=float)
        return (a * np.asarray(u, dtype=float) + b * np.asarray(v, dtype=float) + c) / norm

    def v_at(self, u: float) -> float:
        """Image row of the horizon at column u (inf for a vertical or absent line)."""
        a, b, c = self.coeffs
        return -(a * u + c) / b if abs(b) > _EPS else math.inf

    def endpoints_in_image(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        """The visible part of the line, clipped to the image [-0.5, W-0.5] x [-0.5, H-0.5]; None if the
        horizon is not in view."""
        if self.at_infinity:
            return None
        p = self.foot_px
        t = self.tangent_px
        big = 4.0 * (self.width + self.height)
        return clip_segment(p - big * t, p + big * t, self.width, self.height)


def clip_segment(
    p0: np.ndarray, p1: np.ndarray, width: int, height: int
) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Liang-Barsky clip of the segment p0-p1 to the image rectangle; None if it misses it."""
    x0, y0 = float(p0[0]), float(p0[1])
    dx, dy = float(p1[0]) - x0, float(p1[1]) - y0
    lo, hi = 0.0, 1.0
    for p, q in (
        (-dx, x0 + 0.5),
        (dx, width - 0.5 - x0),
        (-dy, y0 + 0.5),
        (dy, height - 0.5 - y0),
    ):
        if abs(p) < _EPS:
            if q < 0:
                return None
            continue
        r = q / p
        if p < 0:
            lo = max(lo, r)
        else:
            hi = min(hi, r)
        if lo > hi:
            return None
    return (x0 + lo * dx, y0 + lo * dy), (x0 + hi * dx, y0 + hi * dy)


def project_horizon(camera: CameraModel, roll_rad: float, pitch_rad: float) -> HorizonLine:
    """The horizon line of a camera on a body with attitude (roll, pitch); yaw is irrelevant."""
    n = up_in_camera(camera, roll_rad, pitch_rad)
    # n . K^-1 [u v 1] = n0 (u - cx)/fx + n1 (v - cy)/fy + n2
    a = n[0] / camera.fx
    b = n[1] / camera.fy
    c = n[2] - a * camera.cx - b * camera.cy
    norm = math.hypot(a, b)
    if norm < _EPS:
        nan2 = np.full(2, np.nan)
        return HorizonLine(
            n,
            (a, b, c),
            nan2,
            nan2.copy(),
            nan2.copy(),
            math.nan,
            True,
            bool(c > 0),
            camera.width,
            camera.height,
        )
    normal = np.array([a, b]) / norm
    tangent = np.array([-normal[1], normal[0]])  # normal (0, -1) (up in the image) -> tangent (1, 0)
    centre = np.array([camera.cx, camera.cy])
    dist = (a * camera.cx + b * camera.cy + c) / norm
    foot = centre - dist * normal
    angle = math.atan2(-tangent[1], tangent[0])  # v points down: counter-clockwise as seen is -v
    return HorizonLine(n, (a, b, c), normal, tangent, foot, angle, False, False, camera.width, camera.height)
