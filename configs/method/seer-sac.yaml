# SEER on SAC-discrete: the same parts as `seer`, with the regularizer on the actor.
agent:
  kind: sac_discrete
pref:
  enabled: true
  label_smoothing: 0.05
seer:
  graph: true
  eta: 6.0
