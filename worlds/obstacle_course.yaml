# A generated course (ssa_sim.world.schema.ObstacleCourseSpec): 600 m along the x axis from (0, 0), with a
# gantry 80 m from each end whose thin beam is level with a 10 m flight, and 8 random buildings, towers,
# chimneys and gantries between them. Change `seed` for a course no experiment has seen.
name: obstacle_course
seed: 0
description: Seeded obstacle course with thin horizontal beams at camera height.
ground:
  size_m: 2000
generators:
  - kind: obstacle_course
    seed: 0
