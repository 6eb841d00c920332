# Seed 001 Sec. 3.1 (Ramasubramanian & Ray 2007) as a simulation: the DC-motor-driven disk
# (Eqs. 1, 8), unloaded, with injected LuGre friction, a 1000-count encoder, PID 40/5/2 with
# acceleration feedforward (Eq. 9), 0.3 Hz sine of 0.1745 rad. The paper gives no σ0, σ1 and no
# control rate for its rig: the values below are stated assumptions (docs/seed001.md).
# The loaded condition: plant.friction.lugre.{coulomb: 0.26, stiction: 0.80, sigma2: 0.0344,
# stribeck_velocity: 2.4} and compensator.dahl.dahl.coulomb: 0.26 (study ekbf-rig sets them).
kind: ekbf_rig
plant:
  inertia: 0.0056
  damping: 0.0067
  friction:
    model: lugre
    lugre: {coulomb: 0.128, stiction: 0.22, stribeck_velocity: 0.01, sigma2: 0.0276,
            sigma0: 1000, sigma1: 4.733}   # assumed: σ1 = 2 sqrt(σ0 J), critically damped presliding
loop:
  duration: 20
  control_period: 1.0e-3        # assumed 1 kHz: 100 Hz is the paper's logging rate (unstable as a control rate)
  integrator: {method: exact, substeps: 10}
  sensor: {resolution: 0.006283185307179587, rounding: nearest, noise_std: 0}   # 2π/1000 rad
control:
  reference: {amplitude: 0.1745, frequency_Hz: 0.3}
  pid: {kp: 40, ki: 5, kd: 2, feedforward_inertia: 0.0056}
compensator:
  type: none
  dahl:
    dahl: {coulomb: 0.128, tau: 0.0625}
    velocity_source: reference
  adaptive_dahl:
    tau: 0.0625
    qc_friction: 0.1
    qc_coulomb: 1.0e-4
    initial_coulomb: 0
    filter: {form: discrete, process_noise: density, measurement_variance: 3.29e-6}  # q²/12
  kf:
    order: 2
    qc_friction: 2.0e-4
    filter: {form: discrete, process_noise: density, measurement_variance: 3.29e-6}
