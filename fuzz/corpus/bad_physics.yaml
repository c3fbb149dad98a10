robot:
  towers:
    - {base: [0, 0, 0], height: -8, E: 0, I: -1}
    - {base: [0, 0, 0], height: 8, outer_diameter: 0.1, wall: 0.2}
    - {base: [1, 0, 0], height: 8, I: 1e-5, rigid: true}
  platform: {mass: -20, inertia: [[1, 2, 0], [0, 1, 0], [0, 0, -1]], shape: {type: box, size: [1, 1, 1]}}
  cables:
    - {tower: 0, height: 8, distal: [0, 0, 0], area: 0}
    - {tower: 5, height: 8, distal: [0, 0, 0], diameter: -0.01}
    - {tower: 1, height: 8, point: [0, 0, 8], distal: [0, 0, 0]}
    - {tower: 1, height: 8, distal: [0, 0, 0]}
    - {tower: 1, height: 8, distal: [0, 0, 0]}
    - {point: [0, 0, 8], distal: [0, 0, 0], activation_a: -1, activation_b: 0, force_min: 10, force_max: 5}
trajectory: {kind: ellipse, radius_x: -1, max_speed: 0, max_accel: -1, laps: 0, blend_radius: -1}
simulation: {duration: -1, rtol: 0, atol: -1, sample_rate: 0, rest_table_rate: 0, max_step: -1}
output: {rate: 0, precision: 0}
