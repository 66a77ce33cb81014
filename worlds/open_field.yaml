# Open field: flat grass to the far plane, no obstacles. Used for horizon tests and the 250 m control.
name: open_field
seed: 1
description: Flat open field without obstacles.
ground:
  size_m: 12000
  colour: [92, 112, 64]
  colour_b: [124, 122, 84]
  texture: grass
