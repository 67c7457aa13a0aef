# SEER for continuous control with the KL in SAC's units (results/dmc/PLAN.md change 3; not the
# paper's printed form): π̂ ∝ exp(Q_ξ / α) with SAC's current α, and the term η · α · KL(π ‖ π̂)
# = η · E[α log π − Q_ξ], so the policy's entropy stays under SAC's temperature tuning. Otherwise
# `seer`: λ = 0.05, Q_ξ with β = 6, η = 0.1 (decisions.md item 1), PEBBLE's schedule.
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
  eta: 0.1
  tau_reg_alpha: true
