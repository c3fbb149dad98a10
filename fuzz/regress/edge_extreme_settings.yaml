# Times, masses and inertias beyond their ranges; tolerances and steps below their floors: refused at each key.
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
#--set simulation.initial_step=1e300
#--set simulation.max_step=1e-300
#--set simulation.atol=4.9e-324
#--set robot.platform.mass=1.7976931348623157e308
#--set trajectory.hold_end=9223372036854775807
