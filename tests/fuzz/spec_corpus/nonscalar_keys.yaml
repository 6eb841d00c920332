base: mass_lugre_pid
grid:
  [a, b]: [1, 2]
random:
  {x: 1}: {dist: uniform, low: 0, high: 1}
