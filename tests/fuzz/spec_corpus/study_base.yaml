base:
  study: ekbf-rig
  case: loaded_1.0Hz_kf2_trial1
  set: {loop.duration: 0.1}
grid:
  compensator.type: [none, kf]
seeds: 3
seed: 18446744073709551615
