# SEER on SAC-discrete: the same parts as `seer`, with the regularizer on the actor.
agent:
  kind: sac_discrete
  # 0.5 log|A|, not Christodoulou's 0.98: near the maximum entropy the bonus α·H outweighs the
  # per-step cost, so lingering pays more than finishing (docs/algorithms/seer.md item 8).
  target_entropy_scale: 0.5
pref:
  enabled: true
  label_smoothing: 0.05
seer:
  graph: true
  eta: 6.0
