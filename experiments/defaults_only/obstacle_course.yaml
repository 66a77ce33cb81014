# Only the world, the mission and the vehicle, on the generated course: A -> B -> A at 10 m through the
# gantries whose beams are level with the camera (worlds/obstacle_course.yaml).
name: defaults_obstacle_course
world: ../../worlds/obstacle_course.yaml
vehicle: helicopter
mission:
  waypoints:
    - {x_m: 0, y_m: 0, height_m: 10, label: A}
    - {x_m: 600, y_m: 0, height_m: 10, label: B}
    - {x_m: 0, y_m: 0, height_m: 10, label: A}
