# Seed 001's claim, as a sweep: the Kalman estimator (KF, order 2) and adaptive Dahl (EKBF) keep
# tracking when the friction level and the measurement noise change. The rig of Sec. 3.1
# (scenarios/ekbf_rig.yaml), 5 s of its 0.3 Hz sine, the friction level λ (scaling Tc and Ts)
# from a quarter to twice the nominal, encoder noise added on top of the 1000-count quantisation,
# five noise seeds per point.
#   frictionlab sweep sweeps/ekbf_robustness.yaml --db ekbf.sqlite --jobs 2
#   frictionlab sweep report ekbf.sqlite --out sweeps/ekbf_robustness
base:
  scenario: ekbf_rig
  set: {loop.duration: 5}
grid:
  compensator.type: [kf, adaptive_dahl]
  plant.friction.level.offset: [0.25, 0.5, 1.0, 2.0]
  loop.sensor.noise_std: {from: 1.0e-4, to: 1.0e-2, count: 4, scale: log}
seeds: 5
seed: 2007
metrics: [rms_error_rad, max_abs_error_rad, rms_friction_estimate_error_Nm]
