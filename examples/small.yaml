# A small suspended robot for tests and quick runs: two 8 m towers and one fixed anchor on a
# wall, each holding two cables to a 20 kg box that hangs below them, like NIST's RoboCrane
# (an upside-down Stewart platform): six cables for six degrees of freedom, kept taut by gravity.
# SI units; schema in docs/scenario.md.

robot:
  damping: {linear: 2, angular: 0.5}   # light air drag on a small body
  towers:
    - base: [-5, -3, 0]
      height: 8
      E: 200e9
      outer_diameter: 0.2   # a light steel mast: it bends visibly (~1 cm) under a few hundred N
      wall: 0.005
    - base: [5, -3, 0]
      height: 8
      E: 200e9
      outer_diameter: 0.2   # as tower 1
      wall: 0.005
  platform:
    mass: 20
    shape: {type: box, size: [0.6, 0.6, 0.3]}   # uniform box, origin at its centre
  cable_defaults:
    diameter: 0.006         # 6 mm rope for a 200 N load
    force_max: 5000
  # Platform anchors on the top face, radius 0.3 m, half-way between the directions of the
  # upper anchors; each upper anchor holds the two platform anchors next to it.
  cables:
    - {name: left_a, role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
    - {name: left_c, role: upper, tower: 1, height: 8, distal: [-0.25980762113533157, 0.15, 0.15]}
    - {name: right_a, role: upper, tower: 2, height: 8, distal: [0, -0.3, 0.15]}
    - {name: right_b, role: upper, tower: 2, height: 8, distal: [0.25980762113533157, 0.15, 0.15]}
    - {name: wall_b, role: upper, point: [0, 6, 8], distal: [0.25980762113533157, 0.15, 0.15]}
    - {name: wall_c, role: upper, point: [0, 6, 8], distal: [-0.25980762113533157, 0.15, 0.15]}

trajectory:
  kind: polyline
  center: [0, 0, 4]
  waypoints:
    - [0, 0, 4]
    - [1, 0, 4]
    - [1, 1, 4.5]
  blend_radius: 0.2         # round the corner so the speed profile stays smooth
  max_speed: 0.1
  max_accel: 0.05
  hold_start: 1
  hold_end: 2

simulation:
  rest_lengths: pretension
  pretension: {upper: 100, lower: 100, other: 100}   # about half the weight per cable

output:
  rate: 50
