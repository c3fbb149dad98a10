robot:
  platform: {mass: 20, inertia: [1, 1, 1]}
  towers: [{base: [0, 0, 0], I: 1e-5}, {base: [0, 0, 0], I: 1e-5}, {base: [0, 0, 0], I: 1e-5}, {base: [0, 0, 0], I: 1e-5}]
  cables: [{tower: 4, height: 1, distal: [0, 0, 0]}, {tower: 4, height: 1, distal: [0, 0, 0]}, {tower: 4, height: 1, distal: [0, 0, 0]}, {tower: 3, height: 2, distal: [0, 0, 1]}]
trajectory: {kind: polyline, waypoints: [[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]]}
