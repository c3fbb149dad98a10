robot:
  platform: {mass: 20, mass: 21, inertia: [1, 1, 1]}
  towers: [{base: [0, 0, 0], height: 8, I: 1e-5, I: 2e-5}]
  cables: [{tower: 1, height: 8, distal: [0, 0, 0]}]
robot:
  platform: {mass: 3}
simulation: {duration: 1}
simulation: {duration: 2}
