# Section 5.1 on worlds/park.yaml: the far end of the park is (0, 400), the group of trees (12-20 m) covers
# x -45..45, y 0..50 at the start of the park. The aircraft starts at the far end at 30 m (a star), then
# flies south towards a waypoint just past the trees with the order to descend to 0 m (leg_height_m: 0):
# without obstacle avoidance it would fly into the trees or the ground. Two approaches, as in Figure 15.
description: Park, two approaches of the group of trees, ordered down to 0 m.
reach_radius_m: 20
settle: false
waypoints:
  - {x_m: 0, y_m: 420, height_m: 30, label: far_end}
  - {x_m: 0, y_m: -40, leg_height_m: 0, label: trees_1}
  - {x_m: 0, y_m: 420, height_m: 30, label: far_end}
  - {x_m: 0, y_m: -40, leg_height_m: 0, label: trees_2}
