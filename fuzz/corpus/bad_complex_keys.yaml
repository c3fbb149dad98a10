? [robot, x]
: 1
{a: 1}: 2
robot:
  ? platform
  : {mass: 20}
  [1, 2]: 3
  "": empty key
  ~: null key
