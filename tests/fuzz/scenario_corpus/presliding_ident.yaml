# Presliding identification of LuGre sigma0, sigma1 (issue 15): the classic set under a 10 um, 5 Hz sine, 5 nm encoder, 2 mN noise
kind: presliding_ident
truth:
  model: lugre          # Canudas de Wit, Olsson, Astrom, Lischinsky (1995), 1 kg
  lugre: {coulomb: 1.0, stiction: 1.5, stribeck_velocity: 0.001, sigma0: 1.0e5, sigma1: 316.227766, sigma2: 0.4}
experiment: {name: sine, kind: presliding_sine, amplitude: 1.0e-5, frequency_Hz: 5.0, cycles: 2.0, sample_rate_Hz: 2000.0}
sensor: {position_resolution: 5.0e-9, position_noise: 0.0, force_resolution: 0.0, force_noise: 2.0e-3}
fit: {profile_points: 21, profile_span: 30.0}
mass: 1.0
start_factor: 3.0       # the fit starts at 3 sigma0 and sigma1 / 3
seed: 1
