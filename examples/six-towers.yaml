# A six-tower robot, the analysis tests' hexagon (tests/test_analysis_robots.h) as a robot file (the keys
# of a scenario's robot: section at the top level): a regular hexagon of 12 m steel towers 12 m from the
# centre, each with an upper cable from its top and a lower cable from 3 m, to a 200 kg box platform.
# The platform anchors are turned by 20 degrees from their towers' directions (upper +20, lower -20) so
# that the cables have a lever about the vertical axis: J^T has rank 6 at the centre. 12 cables, 6 lower
# ones for the estimator. Try:
#   cdpr statics examples/six-towers.yaml --pose 0,0,5,0,0,0
#   cdpr workspace examples/six-towers.yaml --step 1 -o ws6
# (docs/analyses.md). Coordinates to 12 decimals: 12 (cos, sin)(60 j degrees), 0.35 (cos, sin)(60 j +- 20).

gravity: [0, 0, -9.81]
platform:
  mass: 200
  shape: {type: box, size: [0.7, 0.7, 0.4]}
cable_defaults: {force_min: 10, force_max: 20000}
towers:
  - {base: [12, 0, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [6, 10.392304845413, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-6, 10.392304845413, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-12, 0, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [-6, -10.392304845413, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
  - {base: [6, -10.392304845413, 0], height: 12, E: 200e9, outer_diameter: 0.6, wall: 0.012}
cables:
  - {name: upper1, role: upper, tower: 1, height: 12, distal: [0.328892417275, 0.119707050164, -0.2]}
  - {name: upper2, role: upper, tower: 2, height: 12, distal: [0.060776862183, 0.344682713554, -0.2]}
  - {name: upper3, role: upper, tower: 3, height: 12, distal: [-0.268115555092, 0.22497566339, -0.2]}
  - {name: upper4, role: upper, tower: 4, height: 12, distal: [-0.328892417275, -0.119707050164, -0.2]}
  - {name: upper5, role: upper, tower: 5, height: 12, distal: [-0.060776862183, -0.344682713554, -0.2]}
  - {name: upper6, role: upper, tower: 6, height: 12, distal: [0.268115555092, -0.22497566339, -0.2]}
  - {name: lower1, role: lower, tower: 1, height: 3, distal: [0.328892417275, -0.119707050164, 0.2]}
  - {name: lower2, role: lower, tower: 2, height: 3, distal: [0.268115555092, 0.22497566339, 0.2]}
  - {name: lower3, role: lower, tower: 3, height: 3, distal: [-0.060776862183, 0.344682713554, 0.2]}
  - {name: lower4, role: lower, tower: 4, height: 3, distal: [-0.328892417275, 0.119707050164, 0.2]}
  - {name: lower5, role: lower, tower: 5, height: 3, distal: [-0.268115555092, -0.22497566339, 0.2]}
  - {name: lower6, role: lower, tower: 6, height: 3, distal: [0.060776862183, -0.344682713554, 0.2]}
