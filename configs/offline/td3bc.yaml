# TD3+BC with the true reward (Fujimoto & Gu 2021): α 2.5, states normalised by the dataset's
# mean and std (+1e-3), rewards as they are, policy noise 0.2 clipped at 0.5, actor every 2
# critic updates, batch 256, 1M updates, evaluation every 5000 on 10 episodes.
data:
  normalize_reward: false
  action_clip: 0
  normalize_states: true
td3bc:
  alpha: 2.5
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
train:
  steps: 1000000
  batch: 256
  eval_every: 5000
  eval_episodes: 10
