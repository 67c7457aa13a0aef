# SAC with the true reward (the upper bound), B_Pref's settings: 1000 seed steps, an update per step.
agent:
  kind: sac
  update_every: 1
  batch: 256
train:
  seed_steps: 1000
