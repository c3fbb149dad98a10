robot:
  platform: {mass: 1e, com: [.5., 1_000, 1,5], inertia: [0x10, "100", '3']}
  towers: [{base: [+-1, 0, 0], height: 8abc, E: 2e11e3, I: --1}]
  cables: [{tower: 1.0, height: 8, distal: [0, 0, 0], E: 1e-, area: .}]
simulation: {duration: 10s, rtol: 1e-6 1e-6, sample_rate: 0b101}
output: {precision: 2.5, rate: +}
