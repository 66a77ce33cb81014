# Issue 13, the paper's "large city" (section 6: an ascend-only MAV "is likely to rise to a height above
# most of the higher buildings"): the helicopter with its state estimate across worlds/city_blocks.yaml
# (8 x 8 blocks, mostly 10-40 m, towers 60-120 m), A -> B -> A diagonally through the blocks at 10 m.
# Everything else as the campus's simple path (filter, thresholds, clearance, camera mount, GPS).
# A and B stand 80 m outside the city (x = +-520); the stars force 10 m there.
base: ../simple_path.yaml
name: city_blocks
description: Helicopter with state across the procedural city (the paper's large city), ascend-only.
world: worlds/city_blocks.yaml
mission:
  preset: null
  reach_radius_m: 10
  settle: true
  settle_tolerance_m: 1.0
  waypoints:
    - {x_m: -520, y_m: -160, height_m: 10, label: A}
    - {x_m: 520, y_m: 160, height_m: 10, label: B}
    - {x_m: -520, y_m: -160, height_m: 10, label: A}
duration_s: 1200
ssa:
  policy: ascend
