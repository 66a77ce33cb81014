# Only the world, the mission and the vehicle (docs/defaults.md). The fixed wing's default policy is still the
# paper's raise_waypoint; `--set ssa.policy=envelope` flew seeds 0-4 of both paths with 0 crashes.
name: defaults_complex_path_fixed_wing
world: ../../worlds/tudelft_campus.yaml
mission: complex
vehicle: fixed_wing
