# SAC-discrete with the true reward: the paper's upper bound.
agent:
  kind: sac_discrete
  # 0.5 log|A|, not Christodoulou's 0.98: near the maximum entropy the bonus α·H outweighs the
  # per-step cost, so lingering pays more than finishing (docs/algorithms/seer.md item 8).
  target_entropy_scale: 0.5
