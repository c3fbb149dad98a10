robot:
  gravity: 9.81
  damping: [1, 2]
  towers: {base: [0, 0, 0]}
  platform: [20]
  cables: [[1, 2, 3], 7, {tower: [1], height: {a: 1}, distal: 0, role: 3, name: "bad name!"}]
trajectory: [hold]
simulation: {method: rk4, rest_lengths: yes, sampled_inputs: 1, pretension: 100}
output: {rate: true}
damper: {enabled: yes}
control: {enabled: True, vertical_pid: {antiwindup: maybe}}
