base: mass_lugre_pid
grid:
  loop.seed: [1, 2]
  pid.kp: {from: .inf, to: .nan, count: 100000000}
metrics: []
