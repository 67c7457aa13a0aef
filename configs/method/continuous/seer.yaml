# SEER for continuous control (paper §3.2.2, §3.3; decisions.md items 6-9): SAC (PEBBLE's
# backbone) with label smoothing λ = 0.05, the conservative critic Q_ξ with T^β (β = 6), and
# η · KL(π ‖ π̂), π̂ ∝ exp(Q_ξ / τ_reg), η = 0.1; PEBBLE's schedule (1000 seed steps, 9000
# unsupervised steps, reward epochs 50, an update per step). η = 0.1, not the text's 6
# (decisions.md item 1, revised): at η ≥ 1 the term keeps the policy at maximum entropy and no
# run learns (results/dmc); the paper's later version lists 0.1. `seer-eta6` keeps η = 6.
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
