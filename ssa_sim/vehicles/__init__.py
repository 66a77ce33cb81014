"""Vehicles behind one interface: JSBSim fixed wing (EasyStar-class) and a kinematic helicopter."""
