# Seed 001 Sec. 3.2 (Ramasubramanian & Ray 2007): the two-body gear train of Eqs. 10-13 with LuGre
# friction at the load whose Coulomb and static levels vary per Eqs. 14-15 (they reach zero at
# t = 3.75 s and 8.75 s), PID 200/100/20 with acceleration feedforward (Eq. 9), 0.8 Hz sine.
# Open points of the paper are parameters with the defaults below; docs/seed001.md says why.
kind: ekbf_sim
plant:
  motor_inertia: 0.016
  load_inertia: 0.182
  motor_damping: 1.7
  mesh_damping: 0.6155
  mesh_stiffness: 246.2
  friction:
    model: lugre
    lugre: {coulomb: 0.47, stiction: 0.52, stribeck_velocity: 0.0016, sigma0: 5781, sigma1: 67.7, sigma2: 1.7}
    level: {offset: 0.5, amplitude: 0.5, frequency_Hz: 0.2, phase: 0}
loop:
  duration: 10
  control_period: 1.0e-4        # not stated (Simulink, variable step): 10 kHz, near-continuous for a 25 Hz loop
  integrator: {method: exact, substeps: 2}
  sensor: {resolution: 0, noise_std: 0}   # ideal load-angle measurement
control:
  reference: {amplitude: 4.36e-3, frequency_Hz: 0.8}   # amplitude not stated: see docs/seed001.md
  pid: {kp: 200, ki: 100, kd: 20, feedforward_inertia: 0.198}  # J_ff = Jm + Jl
compensator:
  type: none
  adaptive_dahl:
    tau: 0.05
    qc_friction: 3.0e6
    qc_coulomb: 3.0e6
    initial_coulomb: 0
    filter: {form: discrete, measurement_variance: 2.99e-12}  # R of a 20-bit encoder, q²/12
  kf:
    order: 2
    qc_friction: 300
    filter: {form: discrete, measurement_variance: 2.99e-12}
  adaptive_lugre: {gamma: 20000, k: 1, theta_initial: 1}
