# Every section present: a six-cable robot with sensors, control, wind, filter and damper.
robot:
  gravity: [0, 0, -9.81]
  damping: {linear: 2, angular: 0.5}
  tower_coupling: projected
  towers:
    - {base: [-5, -3, 0], height: 8, E: 200e9, outer_diameter: 0.2, wall: 0.005}
    - {base: [5, -3, 0], height: 8, E: 200e9, I: 1.46e-5}
    - {base: [0, 6, 0], height: 8, rigid: true}
  platform:
    mass: 20
    com: [0, 0, 0]
    inertia: [[0.75, 0, 0], [0, 0.75, 0], [0, 0, 1.2]]
  cable_defaults: {diameter: 0.006, force_max: 5000, E: 1.3e11, eta: 1e8}
  cables:
    - {name: left_a, role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
    - {name: left_c, role: lower, tower: 1, height: 8, distal: [-0.26, 0.15, 0.15], area: 2.8e-5}
    - {name: right_a, role: upper, tower: 2, height: 8, distal: [0, -0.3, 0.15]}
    - {name: right_b, role: lower, tower: 2, height: 8, distal: [0.26, 0.15, 0.15]}
    - {name: wall_b, role: lower, tower: 3, height: 8, distal: [0.26, 0.15, 0.15]}
    - {name: wall_c, role: other, point: [0, 6, 8], distal: [-0.26, 0.15, 0.15], activation_a: 4, activation_b: 1e5}
trajectory:
  kind: ellipse
  center: [0, 0, 4]
  orientation: [0, 0, 0]
  radius_x: 0.5
  radius_y: 0.3
  z_amplitude: 0.1
  phase: 0.5
  laps: 2
  max_speed: 0.1
  max_accel: 0.05
  hold_start: 1
  hold_end: 1
simulation:
  duration: 5
  method: dp45
  rtol: 1e-6
  atol: 1e-6
  max_step: 0.01
  initial_step: 1e-4
  sample_rate: 500
  sampled_inputs: false
  rest_lengths: pretension
  pretension: {upper: 100, lower: 100, other: 100}
  rest_table_rate: 50
  initial_state: {pose: [0, 0, 4, 0, 0, 0], twist: [0, 0, 0, 0, 0, 0]}
output: {rate: 50, precision: 12}
damper: {enabled: true, inertia: 4, mass: 5, stiffness: 3.0728, damping: 0.6171, transverse_inertia: 1}
sensors:
  ideal: false
  seed: 7
  force: {sigma: 5, bias: 0, bias_sigma: 1, bias_walk: 0.1, resolution: 0.1, range: 10000, rate: 0}
  level: {sigma: 1e-4, resolution: 1e-5, range: 1.5}
  imu: {sigma: 1e-4, rate: 100}
control:
  enabled: true
  synchronized: true
  separate: true
  separate_zero_mean: true
  hold_when_invalid: true
  vertical_pid: {kp: 0.01, ki: 0.5, kd: 0, d_filter_tau: 0.02, out_min: -0.2, out_max: 0.2, rate_max: 0.05, antiwindup: clamp}
  attitude_pid: {kp: 0.01, ki: 1, antiwindup: none, tracking_time: 0}
  estimator: {method: lsq, sign_k: 10000, max_iterations: 30, step_tol: 1e-12}
  winch: {tau: 0.05, speed_max: 0.5}
wind:
  enabled: true
  seed: 3
  spectrum: kaimal
  mean_speed: 5
  direction: 1.2
  turbulence_intensity: 0.15
  cutoff_hz: 2
  linearized: true
filter:
  enabled: true
  vertical: {channel1: {order: 2, cutoff: 0.5}, channel2: {order: 4, cutoff: 2}, weights: [0.5, 0.5]}
  attitude: {channel1: {order: 1, cutoff: 1}, channel2: {order: 8, cutoff: 3}, weights: [0.7, 0.3]}
