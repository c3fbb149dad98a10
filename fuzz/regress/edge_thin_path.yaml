# A closed path a million times thinner than wide is a line: its table needed 2^18 intervals and seconds.
towers:
  - {base: [-5, -3, 0], height: 8, rigid: true}
  - {base: [5, -3, 0], height: 8, rigid: true}
  - {base: [0, 6, 0], height: 8, rigid: true}
platform: {mass: 20, shape: {type: box, size: [0.6, 0.6, 0.3]}}
cable_defaults: {diameter: 0.006}
cables:
  - {role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
  - {role: upper, tower: 1, height: 8, distal: [-0.26, 0.15, 0.15]}
  - {role: upper, tower: 2, height: 8, distal: [0, -0.3, 0.15]}
  - {role: upper, tower: 2, height: 8, distal: [0.26, 0.15, 0.15]}
  - {role: upper, tower: 3, height: 8, distal: [0.26, 0.15, 0.15]}
  - {role: upper, tower: 3, height: 8, distal: [-0.26, 0.15, 0.15]}
trajectory: {kind: lemniscate, center: [0, 0, 4], radius_x: 1, radius_y: 0.5}
simulation: {duration: 2, pretension: {upper: 100}}
#--set trajectory.radius_y=1e-300
