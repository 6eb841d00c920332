kind: ekbf_rig
#set loop.duration=0.5
#set plant.friction.lugre.sigma0=1e308
