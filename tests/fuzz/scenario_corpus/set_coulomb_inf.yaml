kind: ekbf_rig
#set plant.friction.lugre.coulomb=.inf
