robot:
  platform: {mass: 20, inertia: [1, 1, 1
  towers:
   - base: [0, 0, 0]
  - height: 8
	cables: "unterminated
