# Only what a new user writes: the world, the mission and the vehicle. Everything else comes from the
# `flown` defaults (ssa_sim/sim/presets.py, docs/defaults.md).
name: defaults_simple_path
world: ../../worlds/tudelft_campus.yaml
mission: simple
vehicle: helicopter
