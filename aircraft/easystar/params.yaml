# EasyStar-class fixed wing (ssa_sim/vehicles/params.py: FixedWingParams). SI units, radians.
vehicle: fixed_wing
aircraft_xml: easystar.xml        # JSBSim aircraft, relative to this file (must be <name>/<name>.xml)
physics_hz: 120                   # JSBSim step; a step() dt must be a whole multiple of 1/physics_hz
body_radius_m: 0.69               # half the 1.37 m span, for crash checks
trim_airspeed_mps: 12.0           # autopilot feed-forwards are the trim at this speed
origin:                           # ENU (0, 0, 0) on the JSBSim globe; ground plane at alt_msl_m
  lat_rad: 0.9076                 # 52.0 deg N (Delft)
  lon_rad: 0.0763                 # 4.37 deg E
  alt_msl_m: 0.0
autopilot:
  airspeed:                       # airspeed by throttle
    kp_per_mps: 0.10
    ki_per_m: 0.03
    climb_ff_per_mps: 0.06        # extra throttle per m/s of commanded climb
    throttle_min: 0.0
    throttle_max: 1.0
  altitude:                       # altitude -> climb rate -> pitch
    k_climb_per_s: 0.4
    climb_max_mps: 2.5
    descent_max_mps: 2.5
    kp_pitch_per_mps: 0.06
    ki_pitch_per_m: 0.03
    pitch_min_rad: -0.35          # -20 deg
    pitch_max_rad: 0.35           # +20 deg
    turn_pitch_gain: 1.0
  pitch:                          # pitch -> elevator (normalised, +1 = 25 deg trailing edge up)
    kp_per_rad: 2.0
    kd_per_radps: 0.25
  lateral:                        # course -> bank -> yaw rate -> rudder (no ailerons)
    k_bank_per_rad: 0.9
    bank_max_rad: 0.45            # 26 deg
    k_rate_per_s: 1.0
    kd_roll: 0.5
    k_rudder_per_radps: 1.0
  stall:
    v_min_mps: 8.0                # stall is ~5.8 m/s (CLmax 1.30 at alpha 13.8 deg)
    alpha_max_rad: 0.17           # 10 deg
    pitch_per_mps: 0.06
    pitch_recover_rad: -0.10
  actuators:
    servo_tau_s: 0.05
    motor_tau_s: 0.10
