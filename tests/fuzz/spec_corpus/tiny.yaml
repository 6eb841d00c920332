base:
  scenario: mass_lugre_pid
  set: {loop.duration: 0.05, loop.sensor.noise_std: 1.0e-6}
grid:
  feedforward.friction: [false, true]
  plant.friction.lugre.coulomb: {from: 0.5, to: 2.0, count: 3, scale: log}
random:
  plant.inertia: {dist: uniform, low: 0.8, high: 1.2}
  plant.damping: {dist: normal, mean: 0.1, std: 0.05, low: 0.0, high: 0.2}
  pid.kp: {dist: log-uniform, low: 100, high: 10000}
samples: 2
seeds: 2
seed: 7
metrics: [rms_error_m, max_abs_error_m]
keep_traces: false
