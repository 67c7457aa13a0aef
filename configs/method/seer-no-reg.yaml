# Ablation: SEER without the regularizer (η = 0; the graph is still built, for diagnostics).
agent:
  kind: dqn
pref:
  enabled: true
  label_smoothing: 0.05
seer:
  graph: true
  eta: 0.0
