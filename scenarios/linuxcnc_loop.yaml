# The LinuxCNC halrun test loop (linuxcnc/tests/hal_loop.py, docs/linuxcnc.md) offline: a 2 kg
# axis in mm (0.002 N s^2/mm) on LuGre, siggen 10 sin(2 pi 0.45 t) mm -> pid (P, D, FF2 = mass)
# -> flplant, flcomp's output in pid's bias, 1 kHz. linuxcnc_hal_offline runs it beside HAL.
kind: hal_loop
axis:
  model: lugre
  mass: 0.002             # N s^2/mm = 2 kg
  coulomb: 10.0           # N
  static: 15.0            # N
  stribeck_velocity: 10.0 # mm/s
  viscous: 0.02           # N s/mm
  sigma0: 100.0           # N/mm
  sigma1: 0.3             # N s/mm
siggen: {amplitude: 10.0, frequency: 0.45}
pid: {pgain: 20.0, dgain: 0.4, ff2: 0.002}
flcomp:
  kf_order: 2
  mode: 1
  mass: 0.002
  coulomb: 10.0
  static: 15.0
  stribeck_velocity: 10.0
  viscous: 0.02
  observer_kv: 600.0
  observer_ked: 90000.0
  kf_qc: 1.0e7
  kf_r: 1.0e-6
thread: {samples: 3000, period: 0.001, estimate_from: 0.5}
