kind: mass_pid
#set loop.duration=1e5
#set loop.control_period=1e-12
#set loop.integrator.substeps=1000000
