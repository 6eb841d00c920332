kind: mass_pid
#set reference.radius=.inf
#set loop.seed=18446744073709551615
#set a.=1
#set .a=1
#set a..b=1
#set new.deep.key=[1, {x: 2}]
