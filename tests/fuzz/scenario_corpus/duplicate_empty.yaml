kind: mass_pid
loop: {duration: 1, duration: 2}
pid: {kp: ~}
