robot:
  platform: {mass: .nan, com: [.inf, -.inf, .NaN], inertia: [nan, inf, -Infinity]}
  towers: [{base: [0, 0, 0], height: .Inf, I: NAN}]
  cables: [{tower: 1, height: 8, distal: [0, 0, 0], E: -.INF}]
simulation: {duration: .nan}
