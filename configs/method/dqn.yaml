# DQN with the true reward.
agent:
  kind: dqn
