kind: feeddrive
#set loop.control_period=10
#set loop.record_period=.inf
#set loop.limits.trace_mb=.inf
#set plant.damping=4.9e-324
