# TD3 (Fujimoto et al. 2018) with the true reward.
agent:
  kind: td3
  update_every: 1
  batch: 256
train:
  seed_steps: 1000
