"""Tools that build data sets, score renders against photographs or profile a stage: used from the
command line (ssa_sim.cli) and by experiments/, never by the simulation itself."""
