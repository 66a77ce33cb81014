"""Frames, rotations and unit conversions: the one module where they live.

Conventions (used everywhere in ssa_sim):
- World frame ENU: x east, y north, z up, metres.
- Body frame FRD: x forward, y right, z down (aerospace; JSBSim's body frame).
- Attitude: roll phi, pitch theta, yaw psi in radians, aerospace Z-Y-X order. Yaw psi is the heading,
  measured from north, clockwise (psi = 0 flies north, psi = pi/2 flies east). Pitch up is positive,
  right wing down is positive roll.
- Camera frame (OpenCV): x right, y down, z along the optical axis. Pixel (u, v) has its centre at
  integer coordinates; u grows to the right, v downwards.
- NED appears only at the JSBSim boundary; feet, knots, slugs and lbf only inside the JSBSim adapter,
  converted with the constants below.
"""

from __future__ import annotations

import math

import numpy as np

# ---- units ---------------------------------------------------------------------------------------
FT_TO_M = 0.3048
M_TO_FT = 1.0 / FT_TO_M
LBF_TO_N = 4.4482216152605
N_TO_LBF = 1.0 / LBF_TO_N
SLUG_TO_KG = 14.593902937
KG_TO_SLUG = 1.0 / SLUG_TO_KG
SLUGFT2_TO_KGM2 = SLUG_TO_KG * FT_TO_M**2
KTS_TO_MS = 1852.0 / 3600.0
LB_TO_KG = 0.45359237
G0 = 9.80665  # standard gravity, m/s^2


def deg(rad: float | np.ndarray) -> float | np.ndarray:
    """Radians to degrees (for display and command-line input only)."""
    return np.degrees(rad)


def rad(degrees: float | np.ndarray) -> float | np.ndarray:
    """Degrees to radians."""
    return np.radians(degrees)


def wrap_pi(angle: float | np.ndarray) -> float | np.ndarray:
    """Wrap an angle to [-pi, pi)."""
    return (
        (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi
        if isinstance(angle, np.ndarray)
        else ((angle + math.pi) % (2 * math.pi) - math.pi)
    )


# ---- rotations -----------------------------------------------------------------------------------
# ENU <-> NED is a fixed permutation with a sign flip; it is its own inverse.
R_ENU_FROM_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
R_NED_FROM_ENU = R_ENU_FROM_NED.T


def rot_ned_from_body(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Direction cosine matrix taking body-frame (FRD) vectors to NED: Rz(yaw) @ Ry(pitch) @ Rx(roll)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rot_enu_from_body(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """DCM taking body-frame (FRD) vectors to the ENU world frame."""
    return R_ENU_FROM_NED @ rot_ned_from_body(roll, pitch, yaw)


def euler_from_rot_ned(r_ned_from_body: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) from a body->NED DCM; yaw in [-pi, pi)."""
    r = r_ned_from_body
    pitch = -math.asin(max(-1.0, min(1.0, r[2, 0])))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return roll, pitch, float(wrap_pi(yaw))


def euler_from_rot_enu(r_enu_from_body: np.ndarray) -> tuple[float, float, float]:
    return euler_from_rot_ned(R_NED_FROM_ENU @ r_enu_from_body)


def enu_to_ned(v: np.ndarray) -> np.ndarray:
    return R_NED_FROM_ENU @ np.asarray(v, dtype=float)


def ned_to_enu(v: np.ndarray) -> np.ndarray:
    return R_ENU_FROM_NED @ np.asarray(v, dtype=float)


def heading_of(vec_enu: np.ndarray) -> float:
    """Heading (from north, clockwise) of a horizontal ENU vector."""
    return math.atan2(float(vec_enu[0]), float(vec_enu[1]))


def forward_enu(yaw: float) -> np.ndarray:
    """Horizontal unit vector (ENU) of heading `yaw`."""
    return np.array([math.sin(yaw), math.cos(yaw), 0.0])


# ---- camera --------------------------------------------------------------------------------------
# Columns are the camera (OpenCV) axes expressed in the body frame: x_cam = body right, y_cam = body down,
# z_cam = body forward.
R_BODY_FROM_CAM = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def rot_body_from_camera(tilt: float = 0.0) -> np.ndarray:
    """Camera mounted looking forward, its optical axis pitched up by `tilt` radians."""
    c, s = math.cos(tilt), math.sin(tilt)
    # Rotation about body y (right) axis by +tilt pitches the forward axis up (body z is down).
    ry = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return ry @ R_BODY_FROM_CAM


def camera_pose_enu(
    position_enu: np.ndarray,
    roll: float,
    pitch: float,
    yaw: float,
    offset_body: np.ndarray | None = None,
    tilt: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """(R_world_from_cam, camera position) in ENU for a body pose and the camera mount."""
    r_wb = rot_enu_from_body(roll, pitch, yaw)
    pos = np.asarray(position_enu, dtype=float)
    if offset_body is not None:
        pos = pos + r_wb @ np.asarray(offset_body, dtype=float)
    return r_wb @ rot_body_from_camera(tilt), pos


# OpenCV camera axes -> OpenGL camera axes (x right, y up, looking along -z).
R_CV_FROM_GL = np.diag([1.0, -1.0, -1.0])


def gl_pose_from_cv(r_world_from_cam_cv: np.ndarray, position: np.ndarray) -> np.ndarray:
    """4x4 camera-to-world pose in the OpenGL convention pyrender expects."""
    pose = np.eye(4)
    pose[:3, :3] = r_world_from_cam_cv @ R_CV_FROM_GL
    pose[:3, 3] = position
    return pose


# ---- Euler-angle kinematics ------------------------------------------------------------------------
def body_rates_from_euler_rates(
    roll: float, pitch: float, roll_rate: float, pitch_rate: float, yaw_rate: float
) -> tuple[float, float, float]:
    """Body rates (p, q, r) about FRD axes from Z-Y-X Euler-angle rates (rad/s)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    return (
        roll_rate - yaw_rate * sp,
        pitch_rate * cr + yaw_rate * sr * cp,
        -pitch_rate * sr + yaw_rate * cr * cp,
    )
