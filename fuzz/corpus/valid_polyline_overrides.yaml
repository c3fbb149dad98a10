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
#--set simulation.duration=20
#--set robot.cables[2].E=120e9
#--set trajectory.center=[0, 0, 5]
#--set robot.damping={linear: 5}
#--set simulation.initial_state.pose=[0, 0, 4, 0, 0, 0]
#--set damper.enabled=true
