# A long park (the paper's section 5 real-world test): 400 m of open lawn running north, with a group
# of trees at its southern (start) end.
#   far end of the park (descend to 30 m here):   (0, 400)
#   group of trees (start of the park):           x -45..45, y 0..50, 12-20 m tall (centre (0, 25))
#   scattered houses along both sides, 8-12 m:    x = +-110, y 20..380 (well off the park's axis)
# Tallest obstacle: 20 m.
name: park
seed: 5
description: Long park with a group of trees at one end.
ground:
  size_m: 12000
  colour: [84, 116, 58]
  colour_b: [112, 124, 74]
  paved_colour: [128, 124, 116]
  paved:
    - [-80, -60, -72, 460]    # footpath along the west side
    - [72, -60, 80, 460]      # footpath along the east side
  patch_scale_m: 150
tree_groups:
  - {name: start_trees, region: [-45, 0, 45, 50], count: 28, height_m: [12, 20], crown_radius_m: [3.5, 6.0],
     crown_fraction: [0.6, 0.75], min_spacing_m: 7}
  - {name: edge_trees_west, region: [-70, 80, -55, 420], count: 8, height_m: [8, 14], min_spacing_m: 30}
  - {name: edge_trees_east, region: [55, 80, 70, 420], count: 8, height_m: [8, 14], min_spacing_m: 30}
boxes:
  - {name: house_w1, x: -110, y: 40, w: 14, d: 10, height: 9, material: brick}
  - {name: house_w2, x: -112, y: 120, w: 16, d: 11, height: 11, material: residential_light}
  - {name: house_w3, x: -108, y: 210, w: 12, d: 12, height: 8, material: brick_dark}
  - {name: house_w4, x: -111, y: 300, w: 18, d: 10, height: 12, material: brick}
  - {name: house_w5, x: -110, y: 380, w: 14, d: 10, height: 9, material: residential_light}
  - {name: house_e1, x: 110, y: 60, w: 15, d: 10, height: 10, material: residential_light}
  - {name: house_e2, x: 112, y: 150, w: 14, d: 12, height: 9, material: brick}
  - {name: house_e3, x: 109, y: 240, w: 16, d: 10, height: 12, material: brick_dark}
  - {name: house_e4, x: 110, y: 330, w: 12, d: 12, height: 8, material: brick}
