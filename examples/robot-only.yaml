# A robot file: the keys of a scenario's `robot:` section at the top level; loading it gives the
# other sections their defaults. This is the robot of examples/paper.yaml with rigid towers: the
# reference case without the tower effect of section III.B (same platform, cables and anchors).
# The defaults hold the platform at (0, 0, 4); on the paper's figure-eight:
#   cdpr run examples/robot-only.yaml --set trajectory.kind=lemniscate --set trajectory.radius_x=4 \
#     --set trajectory.radius_y=4 --set trajectory.hold_start=2 --set trajectory.hold_end=5

gravity: [0, 0, -9.81]
damping: {linear: 10, angular: 2}
tower_coupling: paper
towers:
  - {base: [-10, -10, 0], height: 15, E: 200e9, rigid: true}
  - {base: [10, -10, 0], height: 15, E: 200e9, rigid: true}
  - {base: [10, 10, 0], height: 15, E: 200e9, rigid: true}
  - {base: [-10, 10, 0], height: 15, E: 200e9, rigid: true}
platform:
  mass: 350
  com: [0, 0, 0]
  shape: {type: cylinder, radius: 0.4, height: 0.5}
cable_defaults: {E: 130e9, eta: 1e8, diameter: 0.012, activation_a: 5, activation_b: 2e5, force_min: 0, force_max: 20000}
# upper cables from the tower tops to the bottom rim, lower cables at 4.25 m to the top rim
cables:
  - {name: upper1, role: upper, tower: 1, height: 15, distal: [-0.28284271247461906, -0.28284271247461906, -0.25]}
  - {name: upper2, role: upper, tower: 2, height: 15, distal: [0.28284271247461906, -0.28284271247461906, -0.25]}
  - {name: upper3, role: upper, tower: 3, height: 15, distal: [0.28284271247461906, 0.28284271247461906, -0.25]}
  - {name: upper4, role: upper, tower: 4, height: 15, distal: [-0.28284271247461906, 0.28284271247461906, -0.25]}
  - {name: lower1, role: lower, tower: 1, height: 4.25, distal: [-0.28284271247461906, -0.28284271247461906, 0.25]}
  - {name: lower2, role: lower, tower: 2, height: 4.25, distal: [0.28284271247461906, -0.28284271247461906, 0.25]}
  - {name: lower3, role: lower, tower: 3, height: 4.25, distal: [0.28284271247461906, 0.28284271247461906, 0.25]}
  - {name: lower4, role: lower, tower: 4, height: 4.25, distal: [-0.28284271247461906, 0.28284271247461906, 0.25]}
