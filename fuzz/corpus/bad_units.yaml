robot:
  platform: {mass: 12.5kg, inertia: [1, 1, 1]}
  towers: [{base: [0, 0, 0], I: 1e-5}]
  cables: [{tower: 1, height: 8, distal: [0, 0, 0]}]
