# Figure 9 right: a complex path on the TU Delft campus (worlds/tudelft_campus.yaml) with many waypoints,
# approaching the obstacles from various directions:
#   S1 -> P2  north to south along the architecture slab (50 m),
#   S3 -> P4  north to south over the row of four chimneys (98-110 m) and the power station hall,
#   S5 -> P6  east to west over the aerospace lab wing and the aerospace tower (42 m),
#   and diagonal legs over the generated blocks, the aula and the Mekelpark trees in between.
# Stars (height_m set: S*) force the height back to 10 m; every waypoint has no obstacle within 22 m.
description: Complex path, obstacles approached from the north, east, west and diagonally.
reach_radius_m: 10
settle: true
settle_tolerance_m: 1.0
waypoints:
  - {x_m: -650, y_m: 130, height_m: 10, label: A}
  - {x_m: -200, y_m: 340, height_m: 10, label: S1}
  - {x_m: -200, y_m: -82, label: P2}
  - {x_m: 300, y_m: 340, height_m: 10, label: S3}
  - {x_m: 300, y_m: -80, label: P4}
  - {x_m: 370, y_m: -232, height_m: 10, label: S5}
  - {x_m: -396, y_m: -228, label: P6}
  - {x_m: -650, y_m: 130, height_m: 10, label: A}
