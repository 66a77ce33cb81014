# TU Delft campus, after the paper's Figures 8 and 9 (de Croon et al., "Sky Segmentation Approach to
# Obstacle Avoidance"). Not a survey: a recognisable stand-in with the same kinds of obstacles.
# ENU metres, origin at the campus centre; x east, y north. Campus extent about 1.5 km x 1 km.
#
# Landmarks (for waypoints):
#   simple path (Figure 9 left): A = (-650, 130)  ->  B = (650, 130), straight east along y = 130, and back.
#     Along it, from west to east: low buildings at x = -520, -400, -300 (9-15 m); the 14-storey
#     faculty of architecture at x = -200 (50 m, a north-south slab 22 m x 95 m); low buildings at
#     x = -80, 60, 170 (10-18 m); the four chimneys in a row on the path at x = 280, 292, 304, 316
#     (y = 130; 3.5 m across; 98, 102, 106, 110 m high: the tallest obstacles), just west of the power
#     station hall at x = 350 (24 m); low buildings at x = 450, 560 (8-16 m). Nothing stands within
#     40 m of A or B.
#   faculty of aerospace engineering (blue): long low building centred (0, -260), 190 m x 30 m, 18 m;
#     its tower at (-80, -238), 26 m x 26 m, 42 m; a low lab wing at (70, -215), 12 m.
#   Mekelpark (trees, no buildings): x -20..120, y -170..40.
#   Everything else: generated blocks of 8-20 m buildings on a 140 m street grid (streets centred on
#   x = -750 + 140 k and y = -500 + 140 k), with trees. Tallest obstacle: 110 m (all below 250 m).
name: tudelft_campus
seed: 2010
description: TU Delft campus stand-in (aerospace faculty, architecture high-rise, four chimneys).
ground:
  size_m: 12000
  colour: [86, 110, 60]
  colour_b: [118, 120, 80]
  paved_colour: [122, 122, 118]
  texture: grass
  paved:
    - [-770, -90, 770, -70]      # east-west road south of the path
    - [-770, 190, 770, 210]      # east-west road north of the path
    - [-770, -370, 770, -350]    # southern road (north of the aerospace faculty's car park)
    - [-60, -520, -40, 520]      # Mekelweg (north-south)
    - [390, -520, 410, 520]      # north-south road east of the power station
    - [-130, -320, 130, -290]    # aerospace forecourt
    - [262, 95, 385, 165]        # power station yard

materials:
  power_station: {colour: [142, 120, 104], roof_colour: [84, 80, 78], facade: industrial, storey_m: 6.0}

boxes:
  # ---- faculty of aerospace engineering (the blue building) --------------------------------------
  - {name: aerospace_main, x: 0, y: -260, w: 190, d: 30, height: 18, material: aerospace_blue}
  - {name: aerospace_tower, x: -80, y: -238, w: 26, d: 26, height: 42, material: aerospace_blue}
  - {name: aerospace_lab_wing, x: 70, y: -215, w: 40, d: 55, height: 12, material: aerospace_blue}
  - {name: aerospace_hall, x: -40, y: -205, w: 50, d: 36, height: 14, material: industrial}
  # ---- faculty of architecture: 14 storeys ------------------------------------------------------
  - {name: architecture_tower, x: -200, y: 130, w: 22, d: 95, height: 50, material: architecture}
  - {name: architecture_podium, x: -200, y: 60, w: 60, d: 40, height: 8, material: concrete}
  # ---- power station with the four chimneys -----------------------------------------------------
  - {name: power_station_hall, x: 350, y: 130, w: 40, d: 60, height: 24, material: power_station}
  - {name: power_station_annex, x: 350, y: 80, w: 30, d: 24, height: 11, material: industrial}
  # ---- low buildings along the simple path (y = 130) --------------------------------------------
  - {name: path_low_1, x: -520, y: 130, w: 50, d: 30, height: 12, material: brick}
  - {name: path_low_2, x: -400, y: 125, w: 40, d: 40, height: 9, material: residential_light}
  - {name: path_low_3, x: -300, y: 135, w: 30, d: 60, height: 15, material: office_grey}
  - {name: path_low_4, x: -80, y: 130, w: 60, d: 25, height: 18, material: concrete, yaw_deg: 8}
  - {name: path_low_5, x: 60, y: 128, w: 50, d: 40, height: 14, material: brick_dark}
  - {name: path_low_6, x: 170, y: 132, w: 40, d: 30, height: 10, material: residential_light}
  - {name: path_low_7, x: 450, y: 130, w: 60, d: 40, height: 16, material: office_grey}
  - {name: path_low_8, x: 560, y: 126, w: 30, d: 30, height: 8, material: brick}
  # ---- other faculties near the centre ----------------------------------------------------------
  - {name: library_wedge, x: 150, y: -60, w: 80, d: 50, height: 9, material: glass}
  - {name: aula, x: 40, y: 240, w: 70, d: 45, height: 20, material: concrete_dark}
  - {name: ewi_block, x: -330, y: -250, w: 45, d: 30, height: 20, material: office_grey}

cylinders:
  # The four industrial chimneys (3.5 m across), in a row along the simple path.
  - {name: chimney_1, x: 280, y: 130, radius: 1.75, height: 98, material: chimney}
  - {name: chimney_2, x: 292, y: 130, radius: 1.75, height: 102, material: chimney}
  - {name: chimney_3, x: 304, y: 130, radius: 1.75, height: 106, material: chimney}
  - {name: chimney_4, x: 316, y: 130, radius: 1.75, height: 110, material: chimney}
  - {name: water_tower, x: -600, y: -420, radius: 6, height: 28, material: chimney_concrete}

tree_groups:
  - {name: mekelpark, region: [-20, -170, 120, 40], count: 36, height_m: [9, 17], min_spacing_m: 9}
  - {name: path_trees, region: [-620, 80, 620, 180], count: 26, height_m: [7, 13], min_spacing_m: 25}
  - {name: south_trees, region: [-700, -480, 700, -380], count: 20, height_m: [8, 15], min_spacing_m: 20}

generators:
  - kind: city_blocks
    name: campus
    seed: 7
    origin: [-750, -500]
    blocks: [11, 8]
    block_m: 110
    street_m: 30
    lots_per_side: [1, 3]
    setback_m: 8
    height_m: [8, 20]
    tall_fraction: 0.0
    empty_fraction: 0.3
    materials: [brick, brick_dark, concrete, office_grey, residential_light, industrial]
    street_trees: 0.12
    exclude:
      - [-760, 70, 760, 190]       # the simple path's corridor (explicit buildings only)
      - [-140, -330, 140, -180]    # faculty of aerospace engineering
      - [-30, -180, 130, 50]       # Mekelpark
      - [-250, 30, -150, 190]      # architecture podium
      - [250, 60, 420, 200]        # power station
      - [100, -100, 200, -20]      # library
      - [0, 210, 80, 270]          # aula
      - [-360, -270, -300, -230]   # EWI
      - [-620, -440, -580, -400]   # water tower
