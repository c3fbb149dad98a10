# A polyline robot file with overrides after the marker line (fuzz_scenario.c splits them off).
towers:
  - {base: [-5, -3, 0], height: 8, rigid: true}
  - {base: [5, -3, 0], height: 8, rigid: true}
platform: {mass: 20, shape: {type: cylinder, radius: 0.3, height: 0.3}}
cables:
  - {role: upper, tower: 1, height: 8, distal: [0, -0.3, 0.15]}
  - {role: upper, tower: 1, height: 8, distal: [-0.26, 0.15, 0.15]}
  - {role: upper, tower: 2, height: 8, distal: [0, -0.3, 0.15]}
  - {role: upper, tower: 2, height: 8, distal: [0.26, 0.15, 0.15]}
  - {role: upper, point: [0, 6, 8], distal: [0.26, 0.15, 0.15]}
  - {role: upper, point: [0, 6, 8], distal: [-0.26, 0.15, 0.15]}
trajectory:
  kind: polyline
  waypoints: [[0, 0, 4], [1, 0, 4], [1, 1, 4.5]]
  blend_radius: 0.2
simulation: {pretension: {upper: 100}}
#--set robot.cables[2147483648].E=1
#--set robot.cables[99999999999999999999].E=1
#--set robot.cables[-0].E=1
#--set robot.cables[].E=1
#--set robot.cables[1]x=1
#--set robot.cables[1][2]=1
