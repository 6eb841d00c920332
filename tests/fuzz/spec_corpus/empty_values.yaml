base: {scenario: mass_lugre_pid, set: {pid.kp: ~, loop.duration: }}
grid: {pid.kp: [1, 1, ~, ""]}
