# A phase of 1.8e308 rad once made every interval of the u(sigma) table empty (u0 + 2 pi i / 64 == u0): the
# table build never ended. The phase is taken modulo 2 pi; the scenario loads.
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
#--set trajectory.phase=1.7976931348623157e308
