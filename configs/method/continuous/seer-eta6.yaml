# The `seer` preset with the η = 6 that the paper's text prints (decisions.md item 1): SAC with
# λ = 0.05, Q_ξ with T^β (β = 6), η · KL(π ‖ π̂), π̂ ∝ exp(Q_ξ / τ_reg). Kept for comparison:
# by results/dmc it keeps the policy at maximum entropy and does not learn.
agent:
  kind: sac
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
  eta: 6.0
