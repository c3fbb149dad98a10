robot:
  towers: [{base: [-5, -3, 0], height: 8, rigid: true}, {base: [5, -3, 0], height: 8, rigid: true}]
  platform: {mass: 20, inertia: [1, 1, 1]}
  cables: [{tower: 1, height: 8, distal: [0, 0, 0]}, {tower: 2, height: 8, distal: [0.1, 0, 0]}]
#--set robot.cables[99].area=1
#--set robot.cables[0].E=1
#--set robot.cables[-1].E=1
#--set robot.platform.mass.x=3
#--set simulation=[1, 2
#--set =5
#--set foo
#--set robot..platform=1
