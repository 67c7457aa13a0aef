# PEBBLE's reward learning on the DQN backbone (SEER's backbone), to separate backbone and method.
agent:
  kind: dqn
pref:
  enabled: true
  label_smoothing: 0.0
