# PEBBLE (Lee et al. 2021) for continuous control: SAC, hard labels, 1000 seed steps, 9000
# unsupervised steps, critic reset after the first session, reward epochs 50, an update per step.
agent:
  kind: sac
  update_every: 1
  batch: 256
train:
  seed_steps: 1000
  unsup_steps: 9000
pref:
  enabled: true
  label_smoothing: 0.0
  reward_epochs: 50
