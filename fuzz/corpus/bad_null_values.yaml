robot:
  platform: {mass: ~, inertia: null}
  towers: [~, {base: ~}]
  cables:
  trajectory:
simulation: ~
output: {rate: }
