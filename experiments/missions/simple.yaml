# Figure 9 left: the simple path on the TU Delft campus (worlds/tudelft_campus.yaml): from A to B and back,
# straight along y = 130 m through the low buildings, the 14-storey faculty of architecture (50 m, x = -200)
# and the row of four chimneys (98-110 m, x = 300). Stars (height_m set) force the height back to 10 m:
# the start A, the turn B and the end A. Nothing stands within 40 m of A or B.
description: Simple path A -> B -> A through low buildings, the architecture high-rise and the chimneys.
reach_radius_m: 10
settle: true
settle_tolerance_m: 1.0
waypoints:
  - {x_m: -650, y_m: 130, height_m: 10, label: A}
  - {x_m: 650, y_m: 130, height_m: 10, label: B}
  - {x_m: -650, y_m: 130, height_m: 10, label: A}
