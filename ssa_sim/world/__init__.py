"""Worlds: YAML scene files (schema.py) loaded into obstacles with collision queries (world.py).
Their render geometry is built in ssa_sim.render.geometry."""

from ssa_sim.world.collision import Hit
from ssa_sim.world.world import Obstacle, World, load_world

__all__ = ["Hit", "Obstacle", "World", "load_world"]
