# Constant-velocity friction identification of seed 000 Sec. II on the simulated X axis (PD + observer, Eq. 4 fit)
kind: feeddrive_ident
plant:
  x:
    mass: 30.0
    friction:
      model: lugre        # the paper's identified X curve (beta1 = beta2: no Stribeck effect)
      lugre: {coulomb: 1.25720, stiction: 1.25720, stribeck_velocity: 1.0e-3, sigma0: 3.0e6, sigma1: 2.0e3, sigma2: 227.577}
experiment:
  axis: x
  both_directions: true
  settle_time: 3.0        # >= 5 slow observer time constants (0.48 s)
  average_time: 2.0
  controller:
    mass: 30.0
    k_p: 3500             # Sec. II (units printed swapped there)
    k_d: 150
    observer: {mass: 30.0, k_v: 50, k_ed: 100, gain_scaled_by_mass: true}
fit: {identifiability_z: 3.0, max_relative_std: 0.5, directional: false}
loop:
  control_period: 0.005
  integrator: {method: exact, substeps: 10}
  sensor: {resolution: 2.5e-8, noise_std: 0.0}
  seed: 1
