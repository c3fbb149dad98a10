robot:
  gravity: [0, -9.81]
  platform: {mass: 20, com: [0, 0, 0, 0], inertia: [[1, 0], [0, 1]]}
  towers: [{base: [], height: 8, I: 1e-5}]
  cables: [{tower: 1, height: 8, distal: [0, [0], 0]}]
trajectory: {center: [0, 4], waypoints: [[0, 0], [1, 1, 1, 1]]}
simulation: {initial_state: {pose: [0, 0, 4], twist: [1, 2, 3, 4, 5, 6, 7]}}
