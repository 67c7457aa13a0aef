# SAC-discrete with the true reward: the paper's upper bound.
agent:
  kind: sac_discrete
