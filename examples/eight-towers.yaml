# An eight-tower robot, the analysis tests' octagon (tests/test_analysis_robots.h) as a robot file: a
# regular octagon of 14 m steel towers 10 m from the centre with ONE cable each, alternately from the top
# (upper, odd towers) and from 3 m (lower, even towers), to a 150 kg box platform; the platform anchors,
# 0.42 m out, are turned by +15 (upper) and -15 (lower) degrees from their towers' directions. 8 cables,
# J^T of rank 6, a redundancy of 2: the barycentre's case. Try:
#   cdpr statics examples/eight-towers.yaml --pose 0,0,5,0,0,0 --method barycentre
#   cdpr modes examples/eight-towers.yaml --pose 0,0,5,0,0,0
# (docs/analyses.md). Coordinates to 12 decimals: 10 (cos, sin)(45 j degrees), 0.42 (cos, sin)(45 j +- 15).

gravity: [0, 0, -9.81]
platform:
  mass: 150
  shape: {type: box, size: [0.6, 0.6, 0.4]}
cable_defaults: {force_min: 10, force_max: 15000}
towers:
  - {base: [10, 0, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [7.071067811865, 7.071067811865, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [0, 10, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-7.071067811865, 7.071067811865, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-10, 0, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-7.071067811865, -7.071067811865, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [0, -10, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [7.071067811865, -7.071067811865, 0], height: 14, E: 200e9, outer_diameter: 0.6, wall: 0.012}
cables:
  - {name: upper1, role: upper, tower: 1, height: 14, distal: [0.405688847041, 0.108703998943, -0.2]}
  - {name: lower2, role: lower, tower: 2, height: 3, distal: [0.363730669589, 0.21, 0.2]}
  - {name: upper3, role: upper, tower: 3, height: 14, distal: [-0.108703998943, 0.405688847041, -0.2]}
  - {name: lower4, role: lower, tower: 4, height: 3, distal: [-0.21, 0.363730669589, 0.2]}
  - {name: upper5, role: upper, tower: 5, height: 14, distal: [-0.405688847041, -0.108703998943, -0.2]}
  - {name: lower6, role: lower, tower: 6, height: 3, distal: [-0.363730669589, -0.21, 0.2]}
  - {name: upper7, role: upper, tower: 7, height: 14, distal: [0.108703998943, -0.405688847041, -0.2]}
  - {name: lower8, role: lower, tower: 8, height: 3, distal: [0.21, -0.363730669589, 0.2]}
