# Only what a new user writes: the world, the mission and the vehicle (issue 30, item 12). A straight line
# at 10 m over flat, open ground: nothing to avoid, so every climb is a false detection. The acceptance
# runs it for 120 s (`--duration 120`); the line is long enough that the mission is still flying then.
name: defaults_open_field
world: ../../worlds/open_field.yaml
mission:
  waypoints:
    - {x_m: 0, y_m: 0, height_m: 10}
    - {x_m: 3000, y_m: 0}
vehicle: helicopter
