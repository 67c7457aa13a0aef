# SEER on TD3 (decisions.md item 8): the regulariser surrogate −(η/τ_reg) E_ε[Q_ξ(s, μ(s) + ε)].
agent:
  kind: td3
  update_every: 1
  batch: 256
train:
  seed_steps: 1000
  unsup_steps: 9000
pref:
  enabled: true
  label_smoothing: 0.05
  reward_epochs: 50
seer:
  q_xi: true
  eta: 0.1
