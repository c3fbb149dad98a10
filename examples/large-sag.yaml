# A large robot with sagging ropes (issue 14): four 40 m steel towers 100 m apart (at (+-50, +-50)), a 2 t
# platform, 24 mm Dyneema ropes that hang under their weight (sag: irvine, 975 kg/m^3: 4.3 N/m).
# A robot file: the keys of a scenario's `robot:` section; the other sections take their defaults (the
# platform held at (0, 0, 4) with pre-tensioned rest lengths, computed with the catenary for sagging cables).
# Compare:
#   cdpr run examples/large-sag.yaml --set simulation.duration=10 -o out/sag
#   cdpr run examples/large-sag.yaml --set simulation.duration=10 --set robot.cable_defaults.sag=none -o out/straight
# Measured (10 s held at the target, both commands above): the platform hangs 73.5 mm low with sag and 69.0 mm
# with straight cables: with rigid towers both hold the target (tests/cli_sag_statics.sh: 5.5e-10 m), so this
# is the towers' bending, more with sag because the upper ropes carry the lower ropes' weight too (11.2 kN
# against 10.6 kN). The lower ropes, 70 m nearly level, at 2 kN sag by 1.3 m at mid-span (w L^2 / 8H) and hang
# 66 mm longer than their chord (w^2 L^3 / 24 H^2), against 2.4 mm of elastic stretch: their rest lengths make
# up for it (docs/model.md, sagging cables), and they carry 1.99 kN with sag (1.55 kN straight: there the
# towers' bending slackens them). With the straight cables' rest lengths (before issue 14 item 2) they were
# pulled taut to 6.62 kN and the platform hung 71.0 mm low.
# The same robot scaled from 20 to 200 m of span, and what stretch, tower bending and sag each do to its static
# error: docs/model.md, "Where sag enters a large robot's error budget" (scripts/sag-budget.py).
gravity: [0, 0, -9.81]
damping: {linear: 50, angular: 20}
tower_coupling: paper
towers:
  - {base: [-50, -50, 0], height: 40, E: 200e9, outer_diameter: 1.5, wall: 0.025}
  - {base: [50, -50, 0], height: 40, E: 200e9, outer_diameter: 1.5, wall: 0.025}
  - {base: [50, 50, 0], height: 40, E: 200e9, outer_diameter: 1.5, wall: 0.025}
  - {base: [-50, 50, 0], height: 40, E: 200e9, outer_diameter: 1.5, wall: 0.025}
platform:
  mass: 2000
  com: [0, 0, 0]
  shape: {type: cylinder, radius: 0.8, height: 0.8}
cable_defaults: {E: 130e9, eta: 1e8, diameter: 0.024, activation_a: 5, activation_b: 2e5, force_min: 0,
                 force_max: 100000, sag: irvine, density: 975}
# upper ropes from the tower tops to the bottom rim, lower ropes at 4.4 m to the top rim (level at the target)
cables:
  - {name: upper1, role: upper, tower: 1, height: 40, distal: [-0.5656854249492381, -0.5656854249492381, -0.4]}
  - {name: upper2, role: upper, tower: 2, height: 40, distal: [0.5656854249492381, -0.5656854249492381, -0.4]}
  - {name: upper3, role: upper, tower: 3, height: 40, distal: [0.5656854249492381, 0.5656854249492381, -0.4]}
  - {name: upper4, role: upper, tower: 4, height: 40, distal: [-0.5656854249492381, 0.5656854249492381, -0.4]}
  - {name: lower1, role: lower, tower: 1, height: 4.4, distal: [-0.5656854249492381, -0.5656854249492381, 0.4]}
  - {name: lower2, role: lower, tower: 2, height: 4.4, distal: [0.5656854249492381, -0.5656854249492381, 0.4]}
  - {name: lower3, role: lower, tower: 3, height: 4.4, distal: [0.5656854249492381, 0.5656854249492381, 0.4]}
  - {name: lower4, role: lower, tower: 4, height: 4.4, distal: [-0.5656854249492381, 0.5656854249492381, 0.4]}
