# A 1 kg mass with LuGre friction under PID tracking a 0.5 Hz sine (core study)
kind: mass_pid
plant:
  inertia: 1.0          # kg (a mass: the Inertia plant in linear units)
  damping: 0.0
  friction:
    model: lugre
    lugre: {coulomb: 1.0, stiction: 1.5, stribeck_velocity: 0.001, sigma0: 1.0e5, sigma1: 316.2, sigma2: 0.4}
reference: {amplitude: 0.01, frequency_Hz: 0.5}
pid: {kp: 3948, ki: 24805, kd: 88}
feedforward:
  acceleration: true
  friction: false
  model:
    model: lugre
    lugre: {coulomb: 1.0, stiction: 1.5, stribeck_velocity: 0.001, sigma0: 1.0e5, sigma1: 316.2, sigma2: 0.4}
loop:
  duration: 4.0
  control_period: 0.001
  integrator: {method: exact, substeps: 10}
  sensor: {resolution: 1.0e-6, noise_std: 0.0}
  seed: 1
