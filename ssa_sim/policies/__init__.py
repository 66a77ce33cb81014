"""Avoidance policies: base.py (the interface), registry.py (by name), one module per policy with its
rule (ascend, raise_waypoint + adc_link, deviate, ascend_or_deviate, envelope, steer), config.py (the
experiment's `ssa:` block)."""
