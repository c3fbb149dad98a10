# A robot file: the keys of a scenario's `robot:` section at the top level. Loading it gives the
# other sections their defaults. This is the paper's robot (examples/paper.yaml) with rigid
# towers: the reference case without the tower effect of section III.B.

gravity: [0, 0, -9.81]
damping: {linear: 10, angular: 2}
towers:
  - {base: [-10, -10, 0], height: 15, rigid: true}
  - {base: [10, -10, 0], height: 15, rigid: true}
  - {base: [10, 10, 0], height: 15, rigid: true}
  - {base: [-10, 10, 0], height: 15, rigid: true}
platform:
  mass: 350
  shape: {type: cylinder, radius: 0.4, height: 0.5}
cable_defaults: {E: 130e9, eta: 1e8, diameter: 0.012, activation_a: 5, activation_b: 2e5, force_max: 20000}
cables:
  - {name: upper1, role: upper, tower: 1, height: 15, distal: [-0.28284271247461906, -0.28284271247461906, 0.25]}
  - {name: upper2, role: upper, tower: 2, height: 15, distal: [0.28284271247461906, -0.28284271247461906, 0.25]}
  - {name: upper3, role: upper, tower: 3, height: 15, distal: [0.28284271247461906, 0.28284271247461906, 0.25]}
  - {name: upper4, role: upper, tower: 4, height: 15, distal: [-0.28284271247461906, 0.28284271247461906, 0.25]}
  - {name: lower1, role: lower, tower: 1, height: 3.75, distal: [-0.28284271247461906, -0.28284271247461906, -0.25]}
  - {name: lower2, role: lower, tower: 2, height: 3.75, distal: [0.28284271247461906, -0.28284271247461906, -0.25]}
  - {name: lower3, role: lower, tower: 3, height: 3.75, distal: [0.28284271247461906, 0.28284271247461906, -0.25]}
  - {name: lower4, role: lower, tower: 4, height: 3.75, distal: [-0.28284271247461906, 0.28284271247461906, -0.25]}
