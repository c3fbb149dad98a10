robot:
  towers:
    - &t {base: [-5, -3, 0], height: 8, I: 1e-5}
    - *t
  platform: {mass: &m 20, inertia: [1, 1, 1]}
  cable_defaults: &cd {diameter: 0.006}
  cables:
    - {<<: *cd, tower: 1, height: 8, distal: [0, 0, 0]}
    - {tower: 2, height: *m, distal: *undefined}
