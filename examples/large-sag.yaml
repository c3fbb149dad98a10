# A large robot with sagging ropes (issue 14): four 40 m steel towers 100 m apart (at (+-50, +-50)), a 2 t
# platform, 24 mm Dyneema ropes that hang under their weight (sag: irvine, 975 kg/m^3: 4.3 N/m).
# A robot file: the keys of a scenario's `robot:` section; the other sections take their defaults (the
# platform held at (0, 0, 4) with pre-tensioned rest lengths computed for straight cables). Compare:
#   cdpr run examples/large-sag.yaml -o out/sag
#   cdpr run examples/large-sag.yaml --set robot.cable_defaults.sag=none -o out/straight
# Measured (10 s held at the target, both commands above): the platform hangs 69.0 mm low with straight
# cables and 71.0 mm with sag; the lower ropes, 70 m nearly level, carry 1.55 kN straight but 6.62 kN with
# sag, because the straight rest lengths ignore the ~0.4 m mid-span sag (w L^2 / 8H) and its ~6 mm of chord
# shortening (w^2 L^3 / 24 H^2), comparable to their 8 mm elastic stretch: there sag sets the lower
# ropes' tensions that the estimator reads (docs/model.md, sagging cables). Rest lengths with sag: not done.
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
