# Generated grid city: 8 x 8 blocks of 90 m with 20 m streets, centred on the origin (x, y in -440..440).
# Mostly 10-40 m buildings, about 6 % towers of 60-120 m; street trees. Tallest obstacle below 250 m.
name: city_blocks
seed: 11
description: Procedural grid city (seeded).
ground:
  size_m: 12000
  colour: [98, 114, 70]
  colour_b: [120, 120, 86]
  paved_colour: [118, 117, 112]
  paved: [[-440, -440, 440, 440]]
  texture: pavement
generators:
  - kind: city_blocks
    name: city
    seed: 11
    origin: [-440, -440]
    blocks: [8, 8]
    block_m: 90
    street_m: 20
    lots_per_side: [2, 4]
    setback_m: 3
    height_m: [10, 40]
    tall_fraction: 0.06
    tall_height_m: [60, 120]
    empty_fraction: 0.08
    materials: [brick, brick_dark, concrete, concrete_dark, office_grey, residential_light, glass]
    street_trees: 0.25
