robot:
  platform: {mass: Ã(, inertia: [1, 1, 1]}
  cables: [{name: â‚, tower: 1}]
