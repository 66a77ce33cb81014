# Issue 14 acceptance: the helicopter with its state on the simple path in 5 m/s of wind with light
# turbulence (steady drift + the seeded low-altitude Dryden equivalent of ssa_sim.world.wind).
#   python -m ssa_sim run experiments/sensitivity/simple_path_wind.yaml
base: ../simple_path.yaml
name: simple_path_wind
description: Helicopter with state, simple path, 5 m/s wind from the west, light turbulence.
wind: {speed_mps: 5, from_deg: 270, turbulence: light}
