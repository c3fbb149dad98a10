robot: !!map
  platform: {mass: !!float 20, inertia: !!seq [1, 1, 1]}
  towers: [{base: !custom [0, 0, 0], height: !!str 8}]
  cables: [{tower: !!int 1, height: 8, distal: [0, 0, 0]}]
