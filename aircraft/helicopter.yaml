# Kinematic helicopter (ssa_sim/vehicles/params.py: HelicopterParams). SI units, radians.
# A small electric helicopter as in the paper's SmartUAV validation (section 4.2): 10 m/s cruise.
vehicle: helicopter
physics_hz: 120
body_radius_m: 0.45
attitude_tau_s: 0.15              # closed-loop roll/pitch response
tilt_max_rad: 0.35                # 20 deg: limits acceleration to g tan(20 deg) = 3.6 m/s^2
tilt_rate_max_radps: 1.5
climb_max_mps: 2.5
descent_max_mps: 1.5
vertical_accel_max_mps2: 3.0
yaw_rate_max_radps: 0.8
k_yaw_per_s: 1.5
k_velocity_per_s: 0.8
k_position_per_s: 0.4             # slows down on arrival: speed <= 0.4/s x distance
k_height_per_s: 0.8
k_climb_per_s: 2.0
drag_per_s: 0.12                  # 1.2 m/s^2 at 10 m/s: ~7 deg nose-down in cruise
yaw_gate_rad: 0.6                 # yaw first, then advance
arrive_radius_m: 1.5
