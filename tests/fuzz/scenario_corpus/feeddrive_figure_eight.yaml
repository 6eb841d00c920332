# Biaxial feed drive on a 10 x 6 mm figure-eight under SMCFD: the contouring code on a non-circular path
kind: feeddrive
# SI units throughout (m, s, kg, N). The paper's values converted: positions mm -> m, its force
# unit read as kg mm/s^2 (see include/frictionlab/plant/feed_drive.hpp and docs/seed000.md).
reference: {kind: figure_eight, semi_axis_a: 0.005, semi_axis_b: 0.003, angular_rate: 0.15707963267948966, phase: 0.0}  # 40 s per figure
start_on_path: true
plant:
  x:
    mass: 30.0            # kg, assumption (the paper gives no mass)
    friction:
      model: lugre        # true plant: the paper's identified X curve, Tc = Ts = beta1, sigma2 = beta3
      lugre: {coulomb: 1.25720, stiction: 1.25720, stribeck_velocity: 1.0e-4, sigma0: 3.0e6, sigma1: 2.0e3, sigma2: 227.577}
  y:
    mass: 30.0
    friction:
      model: lugre
      lugre: {coulomb: 1.10685, stiction: 1.10685, stribeck_velocity: 1.0e-4, sigma0: 3.0e6, sigma1: 2.0e3, sigma2: 133.230}
controller:
  smc:
    lambda_t: 10          # Table I
    lambda_n: 20
    beta_t: 1.5
    beta_n: 1.7
    eta_t: 10
    eta_n: 10
    k_t: 1.0e4            # 10 /mm
    k_n: 5.0e4            # 50 /mm
    gain: 20              # K_c
    boundary_layer: 1.0e-5  # delta = 0.01 mm/s
    adaptation_rate: 4.0e7  # rho = 40 /mm^2
    e_max_t: 2.0e-4       # not in the paper: k_t e_max = 2
    e_max_n: 4.0e-5       # not in the paper: k_n e_max = 2
    switching_t: 1.0e-3   # Q, not in the paper: Q/delta = 100 1/s
    switching_n: 1.0e-3
    gain_max: 100         # not in the paper
    mass_x: 30.0
    mass_y: 30.0
    viscous_x: 227.577    # C = beta3 (used only without the Eq. 4 compensator)
    viscous_y: 133.230
    estimate: {sign: consistent}
  friction_compensation: true
  disturbance_observer: true
  compensator_x:
    velocity: reference
    include_viscous: true
    model: {positive: {beta1: 1.25720, beta2: 1.25720, beta3: 227.577, gamma: 2.0, v_o: 1.0e-4}}
  compensator_y:
    velocity: reference
    include_viscous: true
    model: {positive: {beta1: 1.10685, beta2: 1.10685, beta3: 133.230, gamma: 2.0, v_o: 1.0e-4}}
  observer_x: {mass: 30.0, k_v: 40, k_ed: 50, gain_scaled_by_mass: true}   # Table I k_ev, k_ed
  observer_y: {mass: 30.0, k_v: 40, k_ed: 50, gain_scaled_by_mass: true}
  observer_input: residual
loop:
  duration: 40.0          # one figure
  control_period: 0.005   # 5 ms sampling
  integrator: {method: exact, substeps: 10}
  sensor: {resolution: 2.5e-8, noise_std: 0.0}   # 0.025 um encoder
  io_delay_samples: 0
  seed: 1
