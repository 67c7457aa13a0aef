# Ablation: SEER without label smoothing (λ = 0).
agent:
  kind: dqn
pref:
  enabled: true
  label_smoothing: 0.0
seer:
  graph: true
  eta: 6.0
