kind: ekbf_rig
#set plant.inertia=INF
#set pid.kp=
