# A tower 1e308 m tall, a diameter whose square underflows, a tower stiffness E I that underflows: refused.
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
#--set robot.towers[1]={base: [-5, -3, 0], height: 1e308, E: 2e11, I: 1e-3}
#--set robot.cables[2].diameter=4.9e-324
#--set robot.towers[2]={base: [5, -3, 0], height: 8, E: 4.9e-324, I: 1e-3}
