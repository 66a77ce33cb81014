"""Vehicles behind one interface: JSBSim fixed wing (EasyStar-class) and a kinematic helicopter.

    from ssa_sim.vehicles import make_vehicle
    v = make_vehicle("fixed_wing" | "helicopter", params=None, seed=0)
    v.reset(initial_state); state = v.step(nav_command, nav_state, dt_s)

See registry.py for the full interface; jsbsim is imported only when a fixed wing is built.
"""

from ssa_sim.vehicles.registry import VEHICLES, Vehicle, make_vehicle, vehicle_from_file

__all__ = ["VEHICLES", "Vehicle", "make_vehicle", "vehicle_from_file"]
