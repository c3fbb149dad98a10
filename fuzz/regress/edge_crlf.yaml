robot:
  platform: {mass: 1}
