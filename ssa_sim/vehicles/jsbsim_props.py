"""The one table of JSBSim property names ssa_sim uses (JSBSim units: ft, lbf, slug, rad, NED/body).

Nothing outside ssa_sim/vehicles/jsbsim_fdm.py should need these names; it converts to SI with the
constants of ssa_sim.frames.
"""

from __future__ import annotations

# ---- state read every step (in this order by JsbsimFdm.read_state) -----------------------------
LAT_GEOD_RAD = "position/lat-geod-rad"
LON_RAD = "position/long-gc-rad"
H_SL_FT = "position/h-sl-ft"
V_NORTH_FPS = "velocities/v-north-fps"
V_EAST_FPS = "velocities/v-east-fps"
V_DOWN_FPS = "velocities/v-down-fps"
PHI_RAD = "attitude/phi-rad"
THETA_RAD = "attitude/theta-rad"
PSI_RAD = "attitude/psi-rad"
P_RADPS = "velocities/p-rad_sec"
Q_RADPS = "velocities/q-rad_sec"
R_RADPS = "velocities/r-rad_sec"
FBX_LBS = "forces/fbx-total-lbs"  # non-gravitational force (aero + thrust), body x
FBY_LBS = "forces/fby-total-lbs"
FBZ_LBS = "forces/fbz-total-lbs"
VT_FPS = "velocities/vt-fps"  # true airspeed
ALPHA_RAD = "aero/alpha-rad"

STATE_PROPS = (
    LAT_GEOD_RAD, LON_RAD, H_SL_FT,
    V_NORTH_FPS, V_EAST_FPS, V_DOWN_FPS,
    PHI_RAD, THETA_RAD, PSI_RAD,
    P_RADPS, Q_RADPS, R_RADPS,
    FBX_LBS, FBY_LBS, FBZ_LBS,
    VT_FPS, ALPHA_RAD,
)  # fmt: skip

# ---- body velocities (for re-initialising at a new place) ---------------------------------------
U_FPS = "velocities/u-fps"
V_FPS = "velocities/v-fps"
W_FPS = "velocities/w-fps"

# ---- body accelerations (trim residuals) ---------------------------------------------------------
UDOT_FPS2 = "accelerations/udot-ft_sec2"
VDOT_FPS2 = "accelerations/vdot-ft_sec2"
WDOT_FPS2 = "accelerations/wdot-ft_sec2"
PDOT_RADPS2 = "accelerations/pdot-rad_sec2"
QDOT_RADPS2 = "accelerations/qdot-rad_sec2"
RDOT_RADPS2 = "accelerations/rdot-rad_sec2"

# ---- mass ----------------------------------------------------------------------------------------
MASS_SLUGS = "inertia/mass-slugs"

# ---- controls written every step (defined by aircraft/easystar/easystar.xml) ----------------------
PITCH_CMD_NORM = "fcs/pitch-cmd-norm"  # + = nose up, [-1, 1]
YAW_CMD_NORM = "fcs/yaw-cmd-norm"  # + = nose right, [-1, 1]
MOTOR_CMD_NORM = "fcs/motor-cmd-norm"  # [0, 1]
CONTROL_PROPS = (PITCH_CMD_NORM, YAW_CMD_NORM, MOTOR_CMD_NORM)

ELEVATOR_POS_RAD = "fcs/elevator-pos-rad"
RUDDER_POS_RAD = "fcs/rudder-pos-rad"

# ---- initial conditions --------------------------------------------------------------------------
IC_LAT_GEOD_RAD = "ic/lat-geod-rad"
IC_LON_RAD = "ic/long-gc-rad"
IC_H_SL_FT = "ic/h-sl-ft"
IC_U_FPS = "ic/u-fps"
IC_V_FPS = "ic/v-fps"
IC_W_FPS = "ic/w-fps"
IC_PHI_RAD = "ic/phi-rad"
IC_THETA_RAD = "ic/theta-rad"
IC_PSI_RAD = "ic/psi-true-rad"
IC_P_RADPS = "ic/p-rad_sec"
IC_Q_RADPS = "ic/q-rad_sec"
IC_R_RADPS = "ic/r-rad_sec"

# ---- wind and turbulence (written only when the experiment has wind: calm runs never touch them) ---
IC_WIND_DIR_DEG = "ic/vw-dir-deg"  # the direction the air moves TO, from north clockwise
IC_WIND_MAG_FPS = "ic/vw-mag-fps"
WIND_NORTH_FPS = "atmosphere/wind-north-fps"  # steady wind, air velocity NED
WIND_EAST_FPS = "atmosphere/wind-east-fps"
WIND_DOWN_FPS = "atmosphere/wind-down-fps"
GUST_NORTH_FPS = "atmosphere/gust-north-fps"  # added to the steady wind by FGWinds
GUST_EAST_FPS = "atmosphere/gust-east-fps"
GUST_DOWN_FPS = "atmosphere/gust-down-fps"
TURB_TYPE = "atmosphere/turb-type"  # 0 none, 3 Milspec (Dryden), 4 Tustin (Dryden)
TURB_TYPE_MILSPEC = 3
TURB_W20_FPS = "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"
TURB_SEVERITY = "atmosphere/turbulence/milspec/severity"
TURB_RANDOM_SEED = "atmosphere/randomseed"
TOTAL_WIND_NORTH_FPS = "atmosphere/total-wind-north-fps"
TOTAL_WIND_EAST_FPS = "atmosphere/total-wind-east-fps"
TOTAL_WIND_DOWN_FPS = "atmosphere/total-wind-down-fps"
