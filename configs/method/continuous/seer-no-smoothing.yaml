# Ablation: continuous SEER without label smoothing (λ = 0).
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
seer:
  q_xi: true
  eta: 0.1
