# Only the world, the mission and the vehicle: the `flown` defaults fill in the rest (docs/defaults.md).
name: defaults_complex_path
world: ../../worlds/tudelft_campus.yaml
mission: complex
vehicle: helicopter
