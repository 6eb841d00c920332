base: mass_lugre_pid
random:
  plant.inertia: {dist: uniform, low: 4.9e-324, high: 1e-300}
samples: 1000000
seeds: 1000000
