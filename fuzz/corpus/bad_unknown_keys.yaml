robot:
  platfrom: {mass: 20}
  platform: {mas: 20, inertia: [1, 1, 1], colour: red}
  towers: [{base: [0, 0, 0], hieght: 8, I: 1e-5}]
  cables: [{tower: 1, height: 8, distal: [0, 0, 0], lenght: 3}]
trajectroy: {kind: hold}
simulation: {durationn: 3}
extra: 1
