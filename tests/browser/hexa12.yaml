# Six 12 m towers on a hexagon of radius 12 m, each holding an upper and a lower cable: 12 cables
# on a 200 kg box. The browser test of `cdpr view` draws this robot and counts its cables; it is a
# real scenario too (the cables' roles follow the paper's crossed rims, so the estimator applies).
# SI units; schema in docs/scenario.md.

robot:
  damping: {linear: 10, angular: 2}   # as the paper's robot
  towers:
    - {base: [12, 0, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
    - {base: [6, 10.3923048454, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
    - {base: [-6, 10.3923048454, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
    - {base: [-12, 1.46957615898e-15, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
    - {base: [-6, -10.3923048454, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
    - {base: [6, -10.3923048454, 0], height: 12, E: 200e9, outer_diameter: 0.5, wall: 0.01}
  platform:
    mass: 200
    shape: {type: box, size: [1.2, 1.0, 0.4]}   # uniform box, origin at its centre
  cable_defaults:
    diameter: 0.012
    force_max: 20000
  # Upper cables from the tower tops to the bottom face, lower cables at 3.2 m to the top face (the
  # paper's crossed rims), each on the side of the box that faces its tower.
  cables:
    - {name: upper1, role: upper, tower: 1, height: 12, distal: [0.45, 0, -0.2]}
    - {name: upper2, role: upper, tower: 2, height: 12, distal: [0.225, 0.389711431703, -0.2]}
    - {name: upper3, role: upper, tower: 3, height: 12, distal: [-0.225, 0.389711431703, -0.2]}
    - {name: upper4, role: upper, tower: 4, height: 12, distal: [-0.45, 5.51091059616e-17, -0.2]}
    - {name: upper5, role: upper, tower: 5, height: 12, distal: [-0.225, -0.389711431703, -0.2]}
    - {name: upper6, role: upper, tower: 6, height: 12, distal: [0.225, -0.389711431703, -0.2]}
    - {name: lower1, role: lower, tower: 1, height: 3.2, distal: [0.45, 0, 0.2]}
    - {name: lower2, role: lower, tower: 2, height: 3.2, distal: [0.225, 0.389711431703, 0.2]}
    - {name: lower3, role: lower, tower: 3, height: 3.2, distal: [-0.225, 0.389711431703, 0.2]}
    - {name: lower4, role: lower, tower: 4, height: 3.2, distal: [-0.45, 5.51091059616e-17, 0.2]}
    - {name: lower5, role: lower, tower: 5, height: 3.2, distal: [-0.225, -0.389711431703, 0.2]}
    - {name: lower6, role: lower, tower: 6, height: 3.2, distal: [0.225, -0.389711431703, 0.2]}

trajectory:
  kind: ellipse
  center: [0, 0, 3]
  radius_x: 2
  radius_y: 1.5
  laps: 1
  max_speed: 0.5
  max_accel: 0.25
  hold_start: 1
  hold_end: 1

simulation:
  rest_lengths: pretension
  pretension: {upper: 1500, lower: 1500, other: 1000}

output:
  rate: 100

damper:
  enabled: true
  inertia: 2
  mass: 20
  stiffness: 300
  damping: 10
  transverse_inertia: 0.5

wind:
  enabled: true
  seed: 2
  spectrum: white
  mean_speed: 8
  turbulence_intensity: 0.2
  cutoff_hz: 2
