"""Pinhole camera model of the onboard camera (OpenCV convention, see ssa_sim.frames).

Default: 160x120 pixels, 90 degrees horizontal field of view. That is the field of view of the
Surveyor SRV-1 Blackfin camera's stock 3.6 mm lens on its OV9655 sensor, the camera of the paper's
real-world experiment (section 5.1); it gives 73.7 degrees vertically. Square pixels; the principal
point is the image centre, ((W-1)/2, (H-1)/2) with pixel centres at integer coordinates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class CameraModel:
    width: int = 160
    height: int = 120
    hfov_rad: float = math.radians(90.0)
    tilt_rad: float = 0.0  # optical axis pitched up from the body x axis
    offset_body_m: tuple[float, float, float] = (0.15, 0.0, 0.0)  # mount point, body FRD
    near_m: float = 0.1
    far_m: float = 6000.0
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.width < 8 or self.height < 8:
            raise ValueError("camera image must be at least 8x8 pixels")
        if not (0.0 < self.hfov_rad < math.pi):
            raise ValueError("horizontal field of view must lie in (0, 180) degrees")

    @property
    def fx(self) -> float:
        return (self.width / 2.0) / math.tan(self.hfov_rad / 2.0)

    @property
    def fy(self) -> float:
        return self.fx

    @property
    def cx(self) -> float:
        return (self.width - 1) / 2.0

    @property
    def cy(self) -> float:
        return (self.height - 1) / 2.0

    @property
    def vfov_rad(self) -> float:
        return 2.0 * math.atan((self.height / 2.0) / self.fy)

    @cached_property
    def K(self) -> np.ndarray:  # noqa: N802 - the usual name of the intrinsics matrix
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @cached_property
    def K_inv(self) -> np.ndarray:  # noqa: N802
        return np.linalg.inv(self.K)

    def project(self, points_cam: np.ndarray) -> np.ndarray:
        """(N,3) points in the camera frame (z forward) -> (N,2) pixel coordinates (u, v)."""
        p = np.atleast_2d(np.asarray(points_cam, dtype=float))
        return np.stack(
            [self.fx * p[:, 0] / p[:, 2] + self.cx, self.fy * p[:, 1] / p[:, 2] + self.cy], axis=1
        )

    @cached_property
    def pixel_rays(self) -> np.ndarray:
        """(H, W, 3) unit viewing rays of every pixel centre, in the camera frame."""
        u, v = np.meshgrid(np.arange(self.width, dtype=float), np.arange(self.height, dtype=float))
        rays = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy, np.ones_like(u)], axis=-1)
        return rays / np.linalg.norm(rays, axis=-1, keepdims=True)
