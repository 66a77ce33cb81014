"""The closed loop: experiments, missions, the multi-rate simulation, results."""
