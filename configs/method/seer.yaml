# SEER on DQN (paper §3, Algorithm 1; decisions.md items 3-5): preferences with label smoothing
# λ = 0.05, the graph memory Q̂ built from the replay transitions, and η · KL(π ‖ π̂) with η = 6.
agent:
  kind: dqn
pref:
  enabled: true
  label_smoothing: 0.05
seer:
  graph: true
  eta: 6.0
