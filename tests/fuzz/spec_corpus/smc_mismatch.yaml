# Seed 000's claim, as a sweep: SMC vs ASMC, with and without the Eq. 4 friction compensator, when
# the plant's friction differs from the compensator's model. The biaxial feed drive on the 4 mm
# circle (scenarios/feeddrive_circle.yaml), the first 5 s; the plant's friction level λ on X and
# on Y from half to 1.5 times what the compensator assumes; three random X table masses per point.
#   frictionlab sweep sweeps/smc_mismatch.yaml --db smc.sqlite --jobs 2
#   frictionlab sweep report smc.sqlite --out sweeps/smc_mismatch
base:
  scenario: feeddrive_circle
  set: {loop.duration: 5}
grid:
  controller.smc.adaptive: [false, true]
  controller.friction_compensation: [false, true]
  plant.y.friction.level.offset: [0.5, 1.0, 1.5]
  plant.x.friction.level.offset: [0.5, 0.75, 1.0, 1.25, 1.5]
random:
  plant.x.mass: {dist: uniform, low: 27, high: 33}
samples: 3
seed: 2022
metrics: [contour_error_mean_um, contour_error_max_um, control_std_x_N]
